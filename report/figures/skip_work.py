"""Restricted vs full density/temperature advection: same bits, less time."""
import pandas as pd


def build(ctx):
    rows = []
    for c in ctx.cases:
        scene = str(c.sweep.get("scene", "")).split("/")[-1].replace(".json", "")
        t = c.timings
        rows.append({"scene": scene, "restricted": c.sweep.get("restrict_scalars"),
                     "advect_scalars ms/step": 1e3 * t.get("phase_advect_scalars_seconds_per_step", float("nan")),
                     "step ms": 1e3 * t.get("step_seconds", float("nan")),
                     "final mass": c.metrics.get("final_mass"), "final kinetic energy": c.metrics.get("final_kinetic_energy")})
    df = pd.DataFrame(rows).sort_values(["scene", "restricted"])
    ctx.table(df, "Time of the scalar advection per step with the smoke-box restriction on and off (timings), and the "
                  "final mass and kinetic energy, which must be identical (the restriction is exact).")
