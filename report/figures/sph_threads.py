"""WCSPH step time per phase with 1 and 2 threads (the seed's OpenMP attempt redone)."""
from pathlib import Path

import numpy as np
import pandas as pd

PHASES = ["neighbours", "density", "pressure", "accelerations", "integrate"]  # integrate includes walls and checks


def build(ctx):
    rows = []
    for c in ctx.cases:
        t, m = c.timings, c.metrics
        scene = Path(str(c.sweep.get("scene", c.params.get("scene", "?")))).stem
        rows.append({"scene": scene, "particles": m["particles"], "identical bits": m["identical_bits"],
                     "step 1 thread (ms)": 1e3 * t.get("t1_step", np.nan),
                     "step 2 threads (ms)": 1e3 * t.get("tN_step", np.nan), "speed-up": t.get("speedup", np.nan),
                     "µs per particle-step (1 thread)": 1e6 * t.get("t1_step", np.nan) / m["particles"]})
    ctx.table(pd.DataFrame(rows), "Step time with 1 and 2 threads (wall clock on this 2-core machine, which other jobs "
                                  "share: the speed-up depends on the load) and the bit-identity check of the two runs.")
    fig, axes = ctx.new_figure(ncols=len(ctx.cases), size=(5.5 * len(ctx.cases), 3.6))
    axes = np.atleast_1d(axes)
    for ax, c, row in zip(axes, ctx.cases, rows):
        x = np.arange(len(PHASES))
        ax.bar(x - 0.2, [1e3 * c.timings.get(f"t1_{p}", 0) for p in PHASES], 0.4, label="1 thread")
        ax.bar(x + 0.2, [1e3 * c.timings.get(f"tN_{p}", 0) for p in PHASES], 0.4, label="2 threads")
        ax.set_xticks(x, PHASES, rotation=40, ha="right", fontsize=8)
        ax.set_ylabel("ms per step")
        ax.set_title(f"{row['scene']} ({int(row['particles'])} particles)", fontsize=9)
        ax.legend(fontsize=8)
    ctx.figure(fig, "Time per step of each phase with 1 and 2 threads.")
