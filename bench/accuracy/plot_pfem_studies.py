"""Charts of the PFEM accuracy studies (bench/accuracy/run_pfem): the
channel start-up error against wall time, the dam-break surge front
against Martin & Moyce (1952), and the dam break against its time step
(where it fails)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out = Path(sys.argv[1])
startup = list(csv.DictReader(open(out / "pfem-startup-study.csv")))
fig, ((ax1, ax2), (ax3, ax4)) = plt.subplots(2, 2, figsize=(12, 8.8))
for cells in sorted({int(r["cells"]) for r in startup}):
    rows = [r for r in startup if int(r["cells"]) == cells]
    ax1.loglog([float(r["dt_s"]) for r in rows], [float(r["max_error_of_peak"]) for r in rows], "o-", label=f"{cells} cells across")
    ax2.loglog([float(r["wall_s"]) for r in rows], [float(r["max_error_of_peak"]) for r in rows], "o-", label=f"{cells} cells across")
for ax in (ax1, ax2):
    ax.axhline(0.01, color="grey", ls=":", label="1%")
    ax.set_ylabel("largest |u − u_series| / steady peak")
    ax.legend(fontsize=7)
ax1.set_xlabel("time step Δt [s]")
ax1.set_title("Poiseuille start-up at t = 0.1·H²/ν: error against Δt")
ax2.set_xlabel("wall time of the run [s] (2 cores; ms runs are noisy)")
ax2.set_title("… and against cost")

variants = {"": ("o-", ""), "corrected-": ("s--", ", volume held"), "held-": ("x:", ", p held on the surface")}


def plot_variants(ax, table, x, y, experiment):
    """Each resolution and variant of a dam-break table (docs/<table>-<variant><cells>.csv,
    comment lines skipped) as y against x, with the experiment's column once."""
    first = True
    for k, cells in enumerate((10, 20, 30)):
        for prefix, (style, note) in variants.items():
            with open(out / f"{table}-{prefix}{cells}.csv") as f:
                rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
            xs = [float(r[x]) for r in rows]
            if first:
                ax.plot(xs, [float(r[experiment]) for r in rows], "ks", label="Martin & Moyce (1952)")
                first = False
            ax.plot(xs, [float(r[y]) for r in rows], style, color=f"C{k}", ms=4, lw=0.8 if prefix == "held-" else 1.5,
                    label=f"a/{cells}{note}")


plot_variants(ax3, "dam-break-study", "T", "Z", "Z_martin_moyce")
ax3.set_xlabel("T = t·√(2g/a)")
ax3.set_ylabel("surge front Z = x/a")
ax3.set_title("Dam break (not met: see docs/pfem.md)")
ax3.legend(fontsize=7)

steps = list(csv.DictReader(open(out / "dam-break-time-steps.csv")))
dt = [float(r["time_step_s"]) * 1e3 for r in steps]
ok = [r["exit_code"] == "0" for r in steps]
front = [100 * float(r["largest_front_error"]) for r in steps]
volume = [100 * float(r["largest_volume_change"]) for r in steps]
ax4.plot(dt, front, "-", color="C0", alpha=0.4)
ax4.plot(dt, volume, "-", color="C1", alpha=0.4)
for i, (x, f, v, good, r) in enumerate(zip(dt, front, volume, ok, steps)):
    ax4.plot(x, f, "o" if good else "x", color="C0", ms=8)
    ax4.plot(x, v, "s" if good else "x", color="C1", ms=8)
    if not good:
        ax4.annotate(f"exit 3 at T = {float(r['stopped_at_T']):.2f}", (x, f), textcoords="offset points", xytext=(-20, 8 + 11 * (i % 4)),
                     fontsize=7, arrowprops={"arrowstyle": "-", "lw": 0.5})
ax4.plot([], [], "o", color="C0", label="largest front error over the T reached [%]")
ax4.plot([], [], "s", color="C1", label="largest volume change [%]")
ax4.plot([], [], "kx", label="stopped: step beyond the convective limit (exit 3)")
ax4.set_xscale("log")
ax4.set_xlabel("time step Δt [ms] (fluid.courant 0.05 to 1, a/10)")
ax4.set_ylabel("%")
stable = max(float(r["courant"]) for r, good in zip(steps, ok) if good)
ax4.set_title(f"Dam break against the time step: completes up to Courant {stable:g}")
ax4.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "pfem-accuracy.png", dpi=110)
print(f"wrote {out / 'pfem-accuracy.png'}")

# The residual column at the back wall, H = h/(2a) against τ = t·√(g/a).
fig, ax = plt.subplots(figsize=(6.5, 4.6))
plot_variants(ax, "dam-break-height", "tau", "H", "H_martin_moyce")
ax.set_xlabel("τ = t·√(g/a)")
ax.set_ylabel("residual column H = h/(2a) at the back wall")
ax.set_title("Dam break: the collapsing column")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out / "dam-break-height.png", dpi=110)
print(f"wrote {out / 'dam-break-height.png'}")
