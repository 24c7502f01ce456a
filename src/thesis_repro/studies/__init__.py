"""Studies beyond one case: the quirk ablation, the elastomer divergence evidence, the
analyses beyond the thesis, and the computations behind the report's findings and figures
(:mod:`.findings_evidence`, :mod:`.spectrum_features`), with their settings (``report.yaml``,
:mod:`.settings`).
"""
