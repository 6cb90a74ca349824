"""The plume's source temperature swept through scene overrides: final density, energy and height per temperature."""
import json

import numpy as np
import pandas as pd

KEY = "scene_overrides.sources.0.temperature"


def _scene(c):
    """The scene as the case used it (scene.json, written after the spec's overrides)."""
    return json.loads((c.dir / "scene.json").read_text())


def _temperature(c):
    return float(_scene(c)["sources"][0]["temperature"])


def _centroid_height(c):
    """Height (m) of the smoke's centre of mass in the final density (rows top to bottom, one per cell)."""
    rho = np.asarray(c.pfm("density_final"), dtype=float)
    if rho.ndim == 3:
        rho = rho[..., 0]
    h = float(_scene(c)["cell_size"])
    y = (rho.shape[0] - 1 - np.arange(rho.shape[0]) + 0.5) * h
    total = rho.sum()
    return float((rho.sum(axis=1) * y).sum() / total) if total > 0 else float("nan")


def build(ctx):
    cases = sorted(ctx.cases, key=_temperature)
    steps = cases[0].params.get("steps")
    dt = cases[0].params.get("dt", 0.01)
    fig, axes = ctx.new_figure(ncols=len(cases), size=(3.0 * len(cases), 3.3))
    for ax, c in zip(np.atleast_1d(axes), cases):
        ax.imshow(np.clip(c.pfm("density_final"), 0, 1), cmap="gray", interpolation="nearest")
        ax.set_title(f"source temperature {_temperature(c):g}", fontsize=9)
        ax.axis("off")
    ctx.figure(fig, f"Smoke density (clamped to [0, 1]) after {steps} steps (t = {steps * dt:.2f} s) of the framework's "
                    f"2D plate scene, the source's temperature set from the spec ({KEY}); one scene file for all, each "
                    "case's scene.json holds the scene it ran. A hotter source lifts the smoke to the plate sooner.")
    fig, axes = ctx.new_figure(ncols=2, size=(10, 3.6))
    for c in cases:
        df = c.csv("steps")
        axes[0].plot(df["time"], df["kinetic_energy"], label=f"T = {_temperature(c):g}")
        axes[1].plot(df["time"], df["mass"], label=f"T = {_temperature(c):g}")
    axes[0].set_ylabel("kinetic energy ½Σu²h²")
    axes[1].set_ylabel("smoke mass Σρh²")
    ctx.time_axes(axes, legend=True)
    ctx.figure(fig, "Kinetic energy and smoke mass per step for each source temperature: the buoyancy β T drives the "
                    "flow, so the energy grows with T. The source cell's density is set every step, so the smoke mass "
                    "follows how much smoke the flow carries out of that cell: it grows with T too.")
    ctx.table(pd.DataFrame([{"source temperature (scene.json)": _temperature(c),
                             "overridden (manifest)": json.dumps(c.manifest.get("scenes", {}).get("scene", {}).get("overridden", {})),
                             "final kinetic energy": c.metrics["final_kinetic_energy"],
                             "final smoke mass": c.metrics["final_mass"],
                             "centre of mass height (m)": _centroid_height(c)} for c in cases]),
              "Per source temperature: the value the case ran with (from its scene.json and its manifest), the final "
              "kinetic energy and smoke mass, and the height of the smoke's centre of mass in the final density.")


def headline(ctx):
    cases = sorted(ctx.cases, key=_temperature)
    parts = [f"T {_temperature(c):g}: kinetic energy {c.metrics['final_kinetic_energy']:.3g}, centre of mass "
             f"{_centroid_height(c):.1f} m" for c in cases]
    return "One plume scene, the source temperature swept from the spec: " + "; ".join(parts) + "."
