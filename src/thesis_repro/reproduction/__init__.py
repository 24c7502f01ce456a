"""The reproduction of the thesis tables: the published tables (reference data, read only to
compare), Tables 1 and 2 regenerated from the model (:mod:`.model_tables`), the run
configurations of each table block (:mod:`.run_plan`), the band-statistics tables
(:mod:`.band_tables`), the one lookup of results (:mod:`.results`) and the diff.
"""
