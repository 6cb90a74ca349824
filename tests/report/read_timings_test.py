#!/usr/bin/python3
"""report/make_report.py read_timings: the repeated form and the older flat form."""
import json
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "report"))
from make_report import read_timings  # noqa: E402


class ReadTimings(unittest.TestCase):
    def write(self, data) -> Path:
        d = Path(tempfile.mkdtemp())
        (d / "timings.json").write_text(json.dumps(data))
        return d / "timings.json"

    def test_repeated_form_keeps_median_min_max_and_runs(self):
        p = self.write({"repeat": 3, "load_average": {"before": [1, 1, 1], "after": [2, 2, 2]},
                        "timings": {"render_s": {"median": 2.0, "min": 1.0, "max": 5.0, "runs": [1.0, 2.0, 5.0]}}})
        stats, info = read_timings(p)
        self.assertEqual(stats["render_s"]["median"], 2.0)
        self.assertEqual(stats["render_s"]["runs"], [1.0, 2.0, 5.0])
        self.assertEqual(info["repeat"], 3)
        self.assertEqual(info["load_average"]["after"], [2, 2, 2])

    def test_flat_form_reads_as_one_run(self):
        stats, info = read_timings(self.write({"render_s": 1.5, "note": "x", "flag": True}))
        self.assertEqual(stats, {"render_s": {"median": 1.5, "min": 1.5, "max": 1.5, "runs": [1.5]}})
        self.assertEqual(info["repeat"], 1)

    def test_missing_file_has_no_timings(self):
        stats, info = read_timings(Path(tempfile.mkdtemp()) / "timings.json")
        self.assertEqual(stats, {})
        self.assertEqual(info["repeat"], 0)


if __name__ == "__main__":
    unittest.main()
