"""Whole runs shared by the test modules of tests/runs: one run per scenario and rules per test
process (a run is a pure function of them), so that modules asserting different things of the
same run do not pay for it twice."""

from __future__ import annotations

import functools

from swarmphys import CoverageResult, load_scenario, run_coverage


def cached_run(source: str, rules: str = "swarmphys") -> CoverageResult:
    """The run of a scenario (a bundled name or a file) under a rule set, its events included."""
    return _run(source, rules)  # (one key however it is called: functools.cache keys on the call)


@functools.cache
def _run(source: str, rules: str) -> CoverageResult:
    return run_coverage(load_scenario(source, rules=rules))
