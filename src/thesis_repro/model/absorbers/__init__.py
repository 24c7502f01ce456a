"""Absorber types: the protocol and shared pieces (:mod:`.base`), one module per type, and the
registry that finds them (:mod:`.registry`, built-in types and the ``thesis_repro.absorbers``
entry-point group).
"""
