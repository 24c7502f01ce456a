"""The robustness and sensitivity study: do the thesis's conclusions survive an uncertain model?

One module per step (docs/robustness.md): :mod:`.sampling` (the seeded Saltelli sample of the
uncertain factors, SALib), :mod:`.evaluation` (each sample's band statistics of every design
and speed by the exact periodic steady state, and the conclusions evaluated on them),
:mod:`.rk4_check` (a declared share of the samples integrated by RK4 on the batched engine),
:mod:`.indices` (Sobol' first-order and total indices, SALib, and the bootstrap interval of a
probability), :mod:`.outcomes` (the study's refusal when RK4 and the steady state disagree, then
per conclusion its probability, sensitivities and flipping thresholds, and the response bands).
The study's settings are :class:`thesis_repro.config.robustness.RobustnessStudy`.
"""
