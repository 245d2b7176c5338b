"""Studies over whole runs: ``validate`` (the validation cases and ``validation/report.md``) and
``bench`` (throughput, scaling and start-up as JSON)."""
