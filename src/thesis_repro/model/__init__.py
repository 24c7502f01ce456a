"""The physical model: the crankshaft chain (:mod:`.crankshaft`), the gas-pressure excitation
(:mod:`.excitation`) and the absorber types (:mod:`.absorbers`). Imports only :mod:`thesis_repro.errors`.
"""
