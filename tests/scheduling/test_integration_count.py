"""Counting RK4 integrations from tracked runs: a trajectory run by two jobs was integrated twice."""

from __future__ import annotations

from thesis_repro.execution import count_integrations


def _run(make_case, t_skip: float, pid: int, status: str = "ok", rpm: float = 4000.0) -> dict:
    case = make_case("free_end", rpm)
    case.solver["t_skip"] = t_skip
    return {"parameters": case.to_dict(), "status": status, "invocation_id": 1, "hostname": "node1", "pid": pid,
            "slurm_job_id": None, "output_path": f"runs/thesis/free_end/t{t_skip}/{rpm:g}.nc"}


def test_window_variants_in_one_job_are_one_integration(make_case):
    count = count_integrations([_run(make_case, 0.7, 10), _run(make_case, 0.9, 10), _run(make_case, 0.7, 10,
                                                                                         rpm=5000.0)])
    assert count == (3, 2, 2, ())


def test_a_trajectory_in_two_jobs_is_two_integrations(make_case):  # negative control of the above
    count = count_integrations([_run(make_case, 0.7, 10), _run(make_case, 0.9, 11)])
    assert (count.runs, count.trajectories, count.integrations) == (2, 1, 2)
    assert len(count.repeated) == 1 and "2 jobs" in count.repeated[0]


def test_runs_that_never_integrated_are_not_counted(make_case):
    count = count_integrations([_run(make_case, 0.7, 10, status="failed"), _run(make_case, 0.9, 11, "interrupted")])
    assert count == (0, 0, 0, ())
