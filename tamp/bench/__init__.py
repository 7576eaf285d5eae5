"""Benchmarks: each module has run(quick=False) -> dict, printed as one JSON object by `tamp bench`."""
