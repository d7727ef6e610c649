"""The regression harness: suites that join `sim` and `hri`, metrics, results store, reports, gates."""
