"""Files and records: every results path (:mod:`.layout`), atomic writes, NetCDF case files,
run records, provenance and the tracking store (:mod:`.tracking`).
"""
