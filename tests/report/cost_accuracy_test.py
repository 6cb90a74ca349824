#!/usr/bin/python3
"""report/cost_accuracy.py: the Pareto front and the cheapest setting per error bound."""
import math
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "report"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from cost_accuracy import cheapest, draw_pareto, pareto_front, study_columns  # noqa: E402


class ParetoFront(unittest.TestCase):
    def test_dominated_points_are_off_the_front(self):
        # (1, 10) fast and coarse, (2, 5) in between, (3, 6) slower and worse than (2, 5), (4, 1) slow and fine.
        self.assertEqual(pareto_front([1, 2, 3, 4], [10, 5, 6, 1]), [True, True, False, True])

    def test_ties_keep_both_and_equal_time_keeps_the_more_accurate(self):
        self.assertEqual(pareto_front([1, 1], [2, 2]), [True, True])
        self.assertEqual(pareto_front([1, 1], [2, 3]), [True, False])

    def test_nan_is_never_on_the_front_and_dominates_nothing(self):
        self.assertEqual(pareto_front([math.nan, 2, 1], [0.0, 1, math.nan]), [False, True, False])


class Cheapest(unittest.TestCase):
    def test_fastest_setting_under_each_bound(self):
        df = pd.DataFrame({"setting": ["a", "b", "c"], "time": [1.0, 2.0, 4.0], "error": [0.1, 0.01, 0.001]})
        t = cheapest(df, [0.05, 0.001, 1e-6])
        self.assertEqual(list(t["cheapest setting"]), ["b", "c", "none reaches it"])
        self.assertEqual(t["time"].iloc[0], 2.0)
        self.assertTrue(math.isnan(t["time"].iloc[2]))


class StudyColumns(unittest.TestCase):
    class FakeCase:
        def __init__(self, sweep, metrics, timings):
            self.sweep, self.metrics, self._timings = sweep, metrics, timings

        def timing(self, name):
            return self._timings[name]

    def test_time_error_and_seed_from_the_study_declaration(self):
        study = {"time": "solve_s", "error": "l1", "seed": {"scheme": "sl", "cfl": 4}}
        seed = self.FakeCase({"scheme": "sl", "cfl": 4, "n": 64}, {"l1": 0.25, "linf": 1.0}, {"solve_s": (2.0, 1.5, 3.0)})
        other = self.FakeCase({"scheme": "sl", "cfl": 2, "n": 64}, {"l1": 0.125}, {"solve_s": (4.0, 4.0, 4.0)})
        self.assertEqual(study_columns(seed, study),
                         {"time": 2.0, "time min": 1.5, "time max": 3.0, "error": 0.25, "seed": True})
        self.assertFalse(study_columns(other, study)["seed"])  # one seed key differs
        self.assertFalse(study_columns(other, {"time": "solve_s", "error": "l1"})["seed"])  # no seed declared

    def test_a_missing_error_metric_is_an_error(self):
        case = self.FakeCase({}, {"l1": 0.1}, {"t": (1.0, 1.0, 1.0)})
        with self.assertRaises(KeyError):
            study_columns(case, {"time": "t", "error": "l2"})


class Draw(unittest.TestCase):
    def test_marks_the_seed_and_returns_the_front(self):
        df = pd.DataFrame({"setting": ["a", "seed", "c"], "time": [1.0, 3.0, 4.0], "error": [0.1, 0.2, 0.001],
                           "tmin": [0.9, 2.5, 3.9], "tmax": [1.2, 3.5, 4.4]})
        fig, ax = plt.subplots()
        front = draw_pareto(ax, df, time_min="tmin", time_max="tmax", seed="seed")
        self.assertEqual(front, [True, False, True])
        labels = [t.get_text() for t in ax.texts]
        self.assertIn("seed", labels)  # the seed's setting is labelled although it is off the front
        self.assertEqual(ax.get_xscale(), "log")
        plt.close(fig)


if __name__ == "__main__":
    unittest.main()
