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

from cost_accuracy import cheapest, draw_pareto, pareto_front  # noqa: E402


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
