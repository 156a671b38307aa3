"""A second, independent simulator of the model specification (noise off).

Written from /work/shared/model-spec.md (the arm, the five laws, the metrics) and
docs/model-readings.md (the vessel), not from the Rust code, so that the two can be
compared: `python3 reference/compare.py`.
"""
