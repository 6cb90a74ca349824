"""Step time per phase for 1 and 2 OpenMP threads (the seed's "no visible speed-up")."""
import pandas as pd

PHASES = ["sources", "advect_velocity", "buoyancy", "walls", "project", "advect_scalars"]


def build(ctx):
    rows = []
    for c in ctx.cases:
        scene = str(c.sweep.get("scene", c.params.get("scene", c.label))).split("/")[-1].replace(".json", "")
        t = c.timings
        for ph in PHASES + ["step"]:
            key = f"phase_{ph}_seconds_per_step" if ph != "step" else "step_seconds"
            t1, t2 = t.get(f"threads_1_{key}"), t.get(f"threads_2_{key}")
            if t1 is None or t2 is None:
                continue
            rows.append({"scene": scene, "phase": ph, "1 thread (ms)": 1e3 * t1, "2 threads (ms)": 1e3 * t2,
                         "speed-up": t1 / t2 if t2 > 0 else float("nan")})
        rows.append({"scene": scene, "phase": "identical bits", "1 thread (ms)": float("nan"),
                     "2 threads (ms)": float("nan"), "speed-up": c.metrics.get("identical_bits")})
    df = pd.DataFrame(rows)
    steps = df[df["phase"] == "step"]
    if not steps.empty:
        fig, ax = ctx.new_figure(size=(6.5, 3.4))
        ax.bar(range(len(steps)), steps["speed-up"])
        ax.axhline(1.0, color="gray", lw=0.6)
        ax.set_xticks(range(len(steps)))
        ax.set_xticklabels(steps["scene"], rotation=15, fontsize=8)
        ax.set_ylabel("step time, 1 thread / 2 threads")
        ctx.figure(fig, "Speed-up of a whole step from 1 to 2 OpenMP threads per scene (timings on this 2-core machine; "
                        "loops over fewer than 8,192 cells run on one thread, and so does the whole step of a 2D grid "
                        "up to 128², where two threads measured 0.8-0.96x: SmokeParams::serial_cells).")
    ctx.table(df, "Time per step and phase with 1 and 2 threads, and whether the two runs gave identical bits (1 = yes).")
