"""Studies beyond one case: the quirk ablation, the elastomer divergence evidence and the
analyses beyond the thesis, with their settings (``report.yaml``, :mod:`.settings`).
"""
