"""A reproduction as a Workflow Run Crate (Provenance Run Crate 0.5, docs/provenance.md).

The crate of a results directory describes the workflow (the Snakefile and every rule file and
job script, copied into ``workflow/``), the configuration it ran with (``configuration.json`` in
the crate's ``workflow`` folder, the invocation's effective configuration), the software and
its exact versions (the lock file,
one SoftwareApplication per pinned package), the host, the diff's summary, one action per
Snakemake job (its rule, start and end, the cases it simulated, its output files) and every
output file of the results directory as a data entity with its size and SHA-256
(:mod:`thesis_repro.provenance.hashing`). The output files are referenced where they are when the
crate is written into the results directory itself (the default); a crate written elsewhere
(``-o DIR`` or ``-o FILE.zip``) refers to them by ``file://`` URI, or packs them with
``include_data``.

Built with the ``rocrate`` library; validated with ``roc-validator`` (tests/provenance/).
"""

from __future__ import annotations

import getpass
import hashlib
import io
import json
from pathlib import Path
from typing import NamedTuple

from rocrate.model.computationalworkflow import ComputationalWorkflow
from rocrate.model.contextentity import ContextEntity
from rocrate.rocrate import ROCrate

from thesis_repro.errors import ProvenanceError
from thesis_repro.provenance import project
from thesis_repro.provenance.hashing import FileDigest, digests
from thesis_repro.provenance.snakemake_jobs import Job, workflow_jobs
from thesis_repro.storage.layout import TRACKING_STORE, Layout
from thesis_repro.storage.tracking.records import run_record_files

#: The actionStatus of a finished job (Process Run Crate: the schema.org IRI as a string).
COMPLETED = "http://schema.org/CompletedActionStatus"
#: Folder of the crate that holds the workflow definition and its configuration.
WORKFLOW_FOLDER = "workflow"
CONFIGURATION_FILE = f"{WORKFLOW_FOLDER}/configuration.json"
LOCK_FILE = "requirements.lock"
README_FILE = "README.md"
#: The RO-Crate version of Workflow RO-Crate 1.0 and the Workflow Run Crate profiles 0.5.
RO_CRATE_VERSION = "1.1"
#: Files of a results directory that are not outputs of the run: the tracking store (rebuilt
#: from the run records, and written again when the workflow ends) and the invocation records.
NOT_OUTPUTS = (TRACKING_STORE, f"{TRACKING_STORE}-wal", f"{TRACKING_STORE}-shm", project.METADATA_FILE,
               "ro-crate-preview.html", "README.md")


class WorkflowWithSteps(ComputationalWorkflow):
    """The main workflow of a Provenance Run Crate: a ComputationalWorkflow that lists its steps (HowTo)."""

    TYPES = ["File", "SoftwareSourceCode", "ComputationalWorkflow", "HowTo"]


class RunSummary(NamedTuple):
    """What a crate build did: the crate written, the files described, how many of their
    hashes came from the run records, the jobs."""

    path: Path
    files: int
    recorded_hashes: int
    jobs: int


def latest_invocation(results_dir: Path) -> dict:
    """The last workflow invocation recorded for ``results_dir`` (its invocation record)."""
    invocations = Layout(results_dir).invocations_dir
    records = sorted(invocations.glob("*.json"),
                     key=lambda p: int(p.stem) if p.stem.isdigit() else 0)
    if not records:
        raise ProvenanceError(f"{results_dir}: no workflow invocation recorded "
                              f"({invocations.relative_to(results_dir)}/ is empty or missing): not the results "
                              f"directory of a `snakemake -j2` run")
    return json.loads(records[-1].read_text())


def locked_versions(lock: Path) -> dict[str, str]:
    """``name -> version`` of every ``name==version`` line of a pip lock file."""
    versions = {}
    for line in lock.read_text().splitlines():
        if "==" in line and not line.lstrip().startswith("#"):
            name, _, version = line.strip().partition("==")
            versions[name.strip()] = version.split(";")[0].strip()
    return versions


def output_files(results_dir: Path, skip: tuple[str, ...] = ()) -> list[Path]:
    """Every file of the results directory that the run wrote (sorted), without the tracking
    store, the invocation records, a crate's own files and ``skip`` (relative paths)."""
    skipped = set(NOT_OUTPUTS) | set(skip)
    invocations = Layout(results_dir).invocations_dir
    files = []
    for path in sorted(results_dir.rglob("*")):
        relative = path.relative_to(results_dir)
        if not path.is_file() or relative.as_posix() in skipped or relative.name.startswith("."):
            continue
        if relative.parts[0] == WORKFLOW_FOLDER or path.is_relative_to(invocations):
            continue
        files.append(path)
    return files


def _cases_by_file(results_dir: Path) -> dict[str, dict]:
    """The run record of every case file, by the case file's path relative to ``results_dir``."""
    cases = {}
    for record in run_record_files(results_dir):
        content = json.loads(record.read_text())
        case_file = record.with_name(content.get("netcdf", record.stem + ".nc"))
        cases[case_file.relative_to(results_dir).as_posix()] = content
    return cases


def _diff_summary(results_dir: Path) -> str:
    diff = Layout(results_dir).diff_json
    if not diff.is_file():
        return "no diff (the run did not compute results/diff.json)"
    document = json.loads(diff.read_text())
    tables = [row for row in document.get("summary", []) if row.get("block") == "all"]
    parts = [f"table {row['table']}: {row['cells']} cells, {row.get('sum_outside', 0)} sum and "
             f"{row.get('max_outside', 0)} max outside, {row.get('not_computed', 0)} not computed" for row in tables]
    return f"exit code {document.get('exit_code')} ({document.get('fidelity')} fidelity, tolerance " \
           f"{document.get('tolerance')}); " + "; ".join(parts)


def _one_or_many(values: list):
    """A property's value as RO-Crate 1.1 recommends it: a single value, not a singleton list."""
    return values[0] if len(values) == 1 else values


def _person(crate: ROCrate, agent: str | None, agent_id: str | None) -> ContextEntity:
    name = agent or getpass.getuser()
    return crate.add(ContextEntity(crate, agent_id or f"#agent-{name}", properties={"@type": "Person", "name": name}))


def _software(crate: ROCrate, versions: dict[str, str]) -> list[ContextEntity]:
    return [crate.add(ContextEntity(crate, f"https://pypi.org/project/{name}/{version}/", properties={
        "@type": "SoftwareApplication", "name": name, "softwareVersion": version,
        "url": f"https://pypi.org/project/{name}/"})) for name, version in sorted(versions.items())]


def _workflow(crate: ROCrate, repository: Path, invocation: dict):
    """The main workflow (the Snakefile) with its rule files and scripts, and its one input
    parameter: the workflow configuration, written as the invocation recorded it (canonical
    JSON, so that its SHA-256 is the invocation's config hash)."""
    files = project.workflow_files(repository)
    properties = {"encodingFormat": "text/plain", "name": "thesis-repro: the reproduction of Pope (1997)",
                  "version": invocation.get("git_commit") or "unknown",
                  "conformsTo": {"@id": project.BIOSCHEMAS_WORKFLOW},
                  "creator": {"@id": project.AUTHORS[0]["@id"]}, "license": {"@id": project.LICENSE_ID}}
    workflow = crate.add_workflow(repository / files[0], f"{WORKFLOW_FOLDER}/{files[0]}", main=True,
                                  lang="snakemake", cls=WorkflowWithSteps, properties=properties)
    workflow["url"] = {"@id": workflow.id}
    for name in files[1:]:
        crate.add_file(repository / name, f"{WORKFLOW_FOLDER}/{name}",
                       properties={"encodingFormat": "text/x-python" if name.endswith(".py") else "text/plain"})
    parameter = crate.add(ContextEntity(crate, "#param-configuration", properties={
        "@type": "FormalParameter", "name": "configuration", "additionalType": "File",
        "encodingFormat": "application/json",
        "description": "the workflow configuration (snakemake --configfile over config/config.yaml), effective"}))
    text = invocation.get("config_json") or "{}"
    config_file = crate.add_file(io.StringIO(text), CONFIGURATION_FILE, properties={
        "name": "the workflow configuration of the run", "encodingFormat": "application/json",
        "exampleOfWork": parameter, "contentSize": str(len(text.encode())),
        "sha256": hashlib.sha256(text.encode()).hexdigest()})
    parameter["workExample"] = config_file
    workflow["input"] = parameter
    return workflow, config_file


def _data_entity(crate: ROCrate, path: Path, relative: str, digest: FileDigest, mode: str):
    properties = {"contentSize": str(digest.size), "sha256": digest.sha256,
                  "encodingFormat": _format(path)}
    if mode in ("in_place", "include"):  # in place: the source is the target, nothing is copied
        return crate.add_file(path, relative, properties=properties)
    return crate.add_file(path.resolve().as_uri(), properties={"name": relative, **properties})


#: The media type of each kind of results file.
MEDIA_TYPES = {".nc": "application/x-netcdf", ".json": "application/json", ".csv": "text/csv", ".md": "text/markdown",
               ".tsv": "text/tab-separated-values", ".log": "text/plain", ".html": "text/html"}


def _format(path: Path) -> str:
    return MEDIA_TYPES.get(path.suffix, "application/octet-stream")


def _job_description(job: Job, cases: dict[str, dict]) -> str:
    simulated = [cases[o] for o in job.outputs if o in cases]
    if not simulated:
        return f"Snakemake job of rule {job.rule}: {len(job.outputs)} output file(s)"
    labels = ", ".join(f"{c['design']} {c['rpm']:g} rev/min ({c['fidelity']}, {c['status']})" for c in simulated)
    return f"Snakemake job of rule {job.rule}: simulated {len(simulated)} case(s): {labels}"


def readme_text(name: str, files: int, jobs: int) -> str:
    """The crate's README.md: what it holds and how a reader checks it."""
    return (f"# {name}\n\nA Workflow Run Crate (Provenance Run Crate 0.5) of a run of the thesis-repro workflow: "
            f"{jobs} Snakemake jobs, {files} output files with their size and SHA-256. `{project.METADATA_FILE}` "
            f"describes the workflow (`{WORKFLOW_FOLDER}/Snakefile`), its configuration "
            f"(`{CONFIGURATION_FILE}`), the pinned software (`{WORKFLOW_FOLDER}/{LOCK_FILE}`) and every job.\n\n"
            "Check it with the checkout of the code it names (the workflow's version is the git commit):\n\n"
            "```bash\nthesis-repro verify THIS_CRATE --hashes   # every file against its recorded hashes\n"
            "thesis-repro verify THIS_CRATE            # re-run a sample of the cases and compare\n```\n")


def build_run_crate(results_dir: Path | str, output: Path | str | None = None, include_data: bool = False,
                    workdir: Path | str | None = None, repository: Path | str | None = None,
                    agent: str | None = None, agent_id: str | None = None,
                    skip: tuple[str, ...] = ()) -> RunSummary:
    """Write the run crate of ``results_dir`` to ``output`` (a directory, or a ``.zip`` file;
    default: the results directory itself, referencing the files in place) and return a
    :class:`RunSummary`.

    ``workdir`` is where the workflow ran, whose ``.snakemake/metadata`` has the jobs (default:
    the invocation's working directory, else the results directory's parent, else the current one);
    ``repository`` the checkout with the Snakefile
    (default: this package's); ``agent``/``agent_id`` the person who ran it (default: the
    account name); ``skip``: output files (relative) to leave out, e.g. the crate job's own log.
    """
    results_dir = Path(results_dir).resolve()
    if not Layout(results_dir).runs_root.is_dir():
        raise ProvenanceError(f"{results_dir}: not a results directory of thesis-repro (no runs/ folder; run "
                              f"`snakemake -j2` first)")
    invocation = latest_invocation(results_dir)
    repository = Path(repository or project.REPOSITORY_ROOT)
    if not (repository / "Snakefile").is_file() or not (repository / LOCK_FILE).is_file():
        raise ProvenanceError(f"{repository}: no Snakefile and {LOCK_FILE} (a crate needs the workflow's checkout)")
    target = Path(output).resolve() if output is not None else results_dir
    zipped = target.suffix == ".zip"
    mode = "in_place" if target == results_dir else ("include" if include_data else "reference")
    if mode == "in_place" and include_data:
        raise ProvenanceError("--include-data needs -o DIR or -o FILE.zip outside the results directory")
    candidates = [Path(workdir)] if workdir else [Path(invocation.get("workdir") or "."), results_dir.parent,
                                                  Path.cwd()]
    jobs = next((found for found in (workflow_jobs(place, results_dir) for place in candidates) if found), [])
    if not jobs:
        raise ProvenanceError(f"{results_dir}: no Snakemake job metadata for it in "
                              f"{', '.join(str(p / '.snakemake' / 'metadata') for p in candidates)} (give the "
                              f"workflow's working directory with --workdir)")
    crate = ROCrate(version=RO_CRATE_VERSION)
    files = output_files(results_dir, skip)
    hashes = digests(files)
    cases = _cases_by_file(results_dir)
    entities = {}
    for path in files:
        relative = path.relative_to(results_dir).as_posix()
        entities[relative] = _data_entity(crate, path, relative, hashes[path], mode)

    workflow, config_file = _workflow(crate, repository, invocation)
    crate.add_file(repository / LOCK_FILE, f"{WORKFLOW_FOLDER}/{LOCK_FILE}", properties={
        "name": "the pinned versions of every dependency", "encodingFormat": "text/plain"})
    versions = locked_versions(repository / LOCK_FILE)
    software = _software(crate, versions)
    engine = next(s for s in software if s["name"] == "snakemake")
    workflow["softwareRequirements"] = software
    person = _person(crate, agent, agent_id)
    host = json.loads(invocation.get("host") or "{}")
    location = f"{host.get('hostname', '?')} ({host.get('platform', '?')}, {host.get('cpu_count', '?')} CPUs)"

    tools, steps, job_actions, controls = {}, {}, [], []
    for index, job in enumerate(jobs, start=1):
        if job.rule not in tools:
            tools[job.rule] = crate.add(ContextEntity(crate, f"#rule-{job.rule}", properties={
                "@type": "SoftwareApplication", "name": job.rule, "softwareVersion": invocation.get("git_commit"),
                "description": f"the Snakemake rule {job.rule} (workflow/rules/*.smk)", "url": {"@id": workflow.id}}))
            steps[job.rule] = crate.add(ContextEntity(crate, f"#step-{job.rule}", properties={
                "@type": "HowToStep", "name": job.rule, "position": str(len(steps)), "workExample": tools[job.rule]}))
        action = crate.add(ContextEntity(crate, f"#job-{index}", properties={
            "@type": "CreateAction", "name": f"job {index}: rule {job.rule}",
            "description": _job_description(job, cases), "instrument": tools[job.rule], "agent": person,
            "startTime": job.start, "endTime": job.end, "actionStatus": COMPLETED,
            "object": config_file, "result": _one_or_many([entities[o] for o in job.outputs if o in entities])}))
        job_actions.append(action)
        controls.append(crate.add(ContextEntity(crate, f"#control-{index}", properties={
            "@type": "ControlAction", "name": f"orchestrate job {index} (rule {job.rule})",
            "instrument": steps[job.rule], "object": action,
            "actionStatus": COMPLETED})))
    workflow["hasPart"] = _one_or_many(list(tools.values()))  # the tools it orchestrated (its files: the crate's)
    workflow["step"] = _one_or_many(list(steps.values()))

    diff = crate.add(ContextEntity(crate, "#diff-summary", properties={
        "@type": "PropertyValue", "name": "diff against the published tables", "value": _diff_summary(results_dir)}))
    run = crate.add(ContextEntity(crate, f"#run-{invocation.get('id', 0)}", properties={
        "@type": "CreateAction", "name": f"snakemake run of thesis-repro at {invocation.get('git_commit')}",
        "description": f"{' '.join(json.loads(invocation.get('command') or '[]'))} in {invocation.get('workdir')}: "
                       f"{len(jobs)} jobs, {len(cases)} cases, {len(files)} output files; code "
                       f"{invocation.get('git_commit')} (dirty: {bool(invocation.get('git_dirty'))}); "
                       f"recorded versions {invocation.get('package_versions')}",
        "instrument": workflow, "agent": person, "location": location,
        "startTime": min(job.start for job in jobs), "endTime": max(job.end for job in jobs),
        "actionStatus": COMPLETED,
        "object": config_file, "result": [*entities.values(), diff]}))
    organize = crate.add(ContextEntity(crate, "#orchestration", properties={
        "@type": "OrganizeAction", "name": "the Snakemake orchestration of the run", "instrument": engine,
        "agent": person, "object": _one_or_many(controls), "result": run, "startTime": run["startTime"],
        "endTime": run["endTime"]}))
    for entity in (project.THESIS, *project.THESIS_PEOPLE, *project.AUTHORS):
        crate.add(ContextEntity(crate, entity["@id"], properties={k: v for k, v in entity.items() if k != "@id"}))
    crate.add(ContextEntity(crate, project.LICENSE_ID, properties={"@type": "CreativeWork",
                                                                   "name": project.LICENSE_NAME}))
    root = crate.root_dataset
    root["name"] = f"thesis-repro reproduction: {results_dir.name} ({invocation.get('started_at')})"
    root["description"] = f"A run of the thesis-repro workflow. {project.DESCRIPTION} Diff: {diff['value']}"
    root["license"] = {"@id": project.LICENSE_ID}
    root["datePublished"] = run["endTime"]
    root["author"] = root["publisher"] = {"@id": project.AUTHORS[0]["@id"]}
    root["citation"] = {"@id": project.THESIS["@id"]}
    root["mentions"] = [run, organize, *controls, *job_actions]
    root["conformsTo"] = [{"@id": profile} for profile in (project.PROCESS_RUN_CRATE, project.WORKFLOW_RUN_CRATE,
                                                           project.PROVENANCE_RUN_CRATE, project.WORKFLOW_RO_CRATE)]
    for profile, name in ((project.PROCESS_RUN_CRATE, "Process Run Crate"),
                          (project.WORKFLOW_RUN_CRATE, "Workflow Run Crate"),
                          (project.PROVENANCE_RUN_CRATE, "Provenance Run Crate"),
                          (project.WORKFLOW_RO_CRATE, "Workflow RO-Crate")):
        crate.add(ContextEntity(crate, profile, properties={"@type": "CreativeWork", "name": name,
                                                             "version": profile.rsplit("/", 1)[-1]}))
    crate.add_file(io.StringIO(readme_text(root["name"], len(files), len(jobs))), README_FILE, properties={
        "about": root, "encodingFormat": "text/markdown", "name": "how to read and verify this crate"})
    if zipped:
        target.parent.mkdir(parents=True, exist_ok=True)
        crate.write_zip(target)
    else:
        crate.write(target)
    return RunSummary(target, len(files), sum(d.recorded for d in hashes.values()), len(jobs))
