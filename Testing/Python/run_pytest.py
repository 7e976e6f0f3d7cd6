"""Runs pytest tests and tells ctest what happened: exit 0 when they passed, 77 (the tests'
SKIP_RETURN_CODE) when every test that ran was skipped, 1 otherwise (a failure, an error, or
no test collected). ctest then shows a skip as Not Run instead of Passed.

Usage: python3 run_pytest.py FILE::TEST [more pytest arguments]
"""
import sys

import pytest

SKIPPED = 77


class Outcomes:
    """Counts the tests that passed and that were skipped, in any phase."""

    def __init__(self):
        self.passed = 0
        self.skipped = 0

    def pytest_runtest_logreport(self, report):
        if report.skipped:
            self.skipped += 1
        elif report.when == "call" and report.passed:
            self.passed += 1


outcomes = Outcomes()
status = pytest.main(["-q", "-rs", "-p", "no:cacheprovider", *sys.argv[1:]], plugins=[outcomes])
if status == 0 and outcomes.skipped and not outcomes.passed:
    sys.exit(SKIPPED)
sys.exit(0 if status == 0 else 1)
