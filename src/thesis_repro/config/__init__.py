"""The configuration: loading and validating the shipped defaults and a user's files
(:mod:`.loader`, JSON schemas in ``schemas/``) and the effective configuration of one case
(:mod:`.case`). Imports the model (the absorber types validate their design entries).
"""
