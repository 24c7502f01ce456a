"""The configuration: the loaded configuration as one frozen, typed object
(:mod:`.configuration`: ``Config``), loading and validating the shipped defaults and a user's
files (:mod:`.loader`, JSON schemas in ``schemas/``), the parameter study's grid
(:mod:`.design_grid`), one case as a frozen, typed ``Case`` with its identities (:mod:`.case`)
and the robustness study's section (:mod:`.robustness`). Imports the model (the absorber types
validate their design entries).
"""
