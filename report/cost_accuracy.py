"""Error against run time: the Pareto front of a study's settings and the cheapest setting per error bound.

A study is a table with one row per setting: its run time (the median of repeated timings,
with their min and max when the case was repeated), its error (the study's declared error
measure) and a label naming the setting. A setting is on the front when no other setting is
at least as fast and at least as accurate, and strictly better in one of the two.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd


def pareto_front(times, errors) -> list[bool]:
    """For each point, whether it is on the front (minimising both time and error). NaN points never are."""
    t = np.asarray(times, dtype=float)
    e = np.asarray(errors, dtype=float)
    on = []
    for i in range(len(t)):
        if not (math.isfinite(t[i]) and math.isfinite(e[i])):
            on.append(False)
            continue
        dominated = False
        for j in range(len(t)):
            if j == i or not (math.isfinite(t[j]) and math.isfinite(e[j])):
                continue
            if t[j] <= t[i] and e[j] <= e[i] and (t[j] < t[i] or e[j] < e[i]):
                dominated = True
                break
        on.append(not dominated)
    return on


def study_columns(case, study: dict) -> dict:
    """The columns every study's table has for one case: its time (median, min and max of the
    study's declared timing), its error (the study's declared metric) and whether it is the seed's
    setting (every key of the study's `seed` has the seed's value in the case's sweep; a study
    that names no seed setting has none)."""
    t, t_min, t_max = case.timing(study["time"])
    seed = study.get("seed", {})
    return {"time": t, "time min": t_min, "time max": t_max, "error": case.metrics[study["error"]],
            "seed": bool(seed) and all(case.sweep.get(k) == v for k, v in seed.items())}


def cheapest(df: pd.DataFrame, bounds, time: str = "time", error: str = "error", label: str = "setting") -> pd.DataFrame:
    """One row per error bound ε: the fastest setting whose error is ≤ ε, its time and error, or
    "none reaches it" when no setting does."""
    rows = []
    for eps in bounds:
        ok = df[(df[error] <= eps) & np.isfinite(df[time])]
        if ok.empty:
            rows.append({"error bound": eps, "cheapest setting": "none reaches it", time: np.nan, error: np.nan})
            continue
        best = ok.loc[ok[time].idxmin()]
        rows.append({"error bound": eps, "cheapest setting": best[label], time: best[time], error: best[error]})
    return pd.DataFrame(rows)


def draw_pareto(ax, df: pd.DataFrame, time: str = "time", error: str = "error", label: str = "setting",
                time_min: str | None = None, time_max: str | None = None, seed=None,
                time_unit: str = "s", error_name: str = "error") -> list[bool]:
    """Error against time on log–log axes: every setting as a point (with its min–max time as a bar
    when given), the front joined by a line and labelled, the seed's setting (a label or a
    list of labels) marked with a star. Returns the front mask."""
    front = pareto_front(df[time], df[error])
    seeds = set([seed] if isinstance(seed, str) else (seed or []))
    xs, ys = df[time].to_numpy(float), df[error].to_numpy(float)
    if time_min and time_max:
        lo = xs - df[time_min].to_numpy(float)
        hi = df[time_max].to_numpy(float) - xs
        ax.errorbar(xs, ys, xerr=[np.maximum(lo, 0), np.maximum(hi, 0)], fmt="none", ecolor="0.6", lw=0.8, zorder=1)
    ax.scatter(xs, ys, s=14, c=["C3" if f else "0.55" for f in front], zorder=2)
    order = sorted((x, y) for x, y, f in zip(xs, ys, front) if f)
    if order:
        ax.plot([p[0] for p in order], [p[1] for p in order], "-", color="C3", lw=1, zorder=2, label="Pareto front")
    for x, y, name, f in zip(xs, ys, df[label], front):
        if f or name in seeds:
            ax.annotate(str(name), (x, y), textcoords="offset points", xytext=(4, 3), fontsize=6)
    marked = [(x, y) for x, y, name in zip(xs, ys, df[label]) if name in seeds]
    if marked:
        ax.scatter([m[0] for m in marked], [m[1] for m in marked], marker="*", s=90, facecolors="none",
                   edgecolors="k", zorder=3, label="the seed's setting")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(f"run time ({time_unit}, median" + (" with min–max)" if time_min else ")"))
    ax.set_ylabel(error_name)
    ax.legend(fontsize=7)
    return front
