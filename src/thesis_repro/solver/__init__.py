"""Time integration: the one numba RK4 kernel (:mod:`.kernel`), its inputs built from a case
(:mod:`.inputs`) and :func:`.simulate.simulate`, which runs one case.
"""
