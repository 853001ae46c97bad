"""The IOOS compliance checker (``compliance-checker --test cf:1.8``) run on a file."""

import json
import tempfile
from pathlib import Path

import pytest


def cf_failures(path):
    """The high- and medium-priority CF-1.8 failures of a NetCDF file, as readable lines.

    Runs the checker as ``compliance-checker --test cf:1.8`` does and reads its
    JSON report: every check of those two priorities that did not score
    full marks, with its messages.
    """
    runner = pytest.importorskip("compliance_checker.runner")
    suite = runner.CheckSuite()
    suite.load_all_available_checkers()
    with tempfile.TemporaryDirectory() as folder:
        report = Path(folder) / "report.json"
        runner.ComplianceChecker.run_checker(str(path), ["cf:1.8"], 0, "normal",
                                             output_filename=str(report),
                                             output_format="json")
        result = json.loads(report.read_text())["cf:1.8"]
    failures = []
    for priority in ("high_priorities", "medium_priorities"):
        for check in result[priority]:
            scored, possible = check["value"]
            if scored < possible:
                failures.append(f"{priority}: {check['name']}: {'; '.join(check['msgs'])}")
    assert result["possible_points"] > 50  # the checker did run its CF checks
    return failures
