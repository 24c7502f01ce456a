# One job simulates a chunk of speeds of one design and fidelity (process start-up and
# numba cache loading would otherwise dominate); outputs stay one NetCDF file per case, with
# its run record beside it (the rule's output: a diverged case has a record but no NetCDF).
for chunk_index, chunk_speeds in enumerate(SPEED_CHUNKS):

    rule:
        name:
            f"simulate_speeds_{chunk_index}"
        output:
            [run_record("{fidelity}", "{design}", rpm) for rpm in chunk_speeds],
        params:
            speeds=chunk_speeds,
        log:
            f"{RESULTS}/logs/simulate/{{fidelity}}/{{design}}/chunk{chunk_index}.log",
        script:
            "../scripts/simulate.py"
