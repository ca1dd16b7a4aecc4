"""Dam break (scenes/verify/dam_break.toml) at a range of time steps, to show
where the fluid step fails and that the run says so (exit 3 with the cause):
for each fluid.courant, the run's status, the step and time it stopped at,
the front's largest error against Martin & Moyce over the tabulated T it
reached, the volume change and the wall time.

Usage: dam_break_time_steps.py MILLSIM OUT_CSV [KEY=VALUE...]
(KEY=VALUE: further --set overrides of the scene, e.g.
fluid.volume_correction=false)
"""
import csv
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

millsim, out_csv = sys.argv[1], Path(sys.argv[2])
overrides = [arg for kv in sys.argv[3:] for arg in ("--set", kv)]
scene = Path(__file__).resolve().parents[2] / "scenes" / "verify" / "dam_break.toml"
a = 0.05715  # the column's width in the scene, m
scale = math.sqrt(2 * 9.81 / a)  # T = t·scale
T = [0.41, 0.84, 1.19, 1.43, 1.63, 1.82, 1.97, 2.20, 2.32, 2.50, 2.64, 2.82, 2.96]
Z = [1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67]

rows = []
for courant in (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0):
    with tempfile.TemporaryDirectory() as run:
        # output every 4 ms (at least the largest step, 3.8 ms at Courant 1)
        done = subprocess.run([millsim, "run", str(scene), "--out", run, "--quiet", "--set", f"fluid.courant={courant}",
                               "--set", "output.interval=0.004", *overrides], capture_output=True, text=True)
        summary = json.load(open(Path(run) / "summary.json"))
        with open(Path(run) / "timeseries.csv") as f:
            table = list(csv.reader(f))
    names = [h.split(" [")[0] for h in table[0]]
    series = [dict(zip(names, map(float, r))) for r in table[1:] if r]
    worst, reached = 0.0, 0.0
    for t_scaled, z in zip(T, Z):
        t = t_scaled / scale
        after = next((i for i, r in enumerate(series) if r["time"] >= t), None)
        if after is None or after == 0:
            break
        r0, r1 = series[after - 1], series[after]
        w = (t - r0["time"]) / (r1["time"] - r0["time"])
        front = ((1 - w) * r0["fluid_x_max"] + w * r1["fluid_x_max"]) / a
        worst = max(worst, abs(front / z - 1))
        reached = t_scaled
    error = summary.get("error", {})
    rows.append({"courant": courant, "time_step_s": summary["time_step_s"], "exit_code": done.returncode, "status": summary["status"],
                 "stopped_at_T": error["time_s"] * scale if error else "", "largest_front_error": worst, "up_to_T": reached,
                 "largest_volume_change": summary["fluid"]["largest_volume_change"], "wall_s": summary["wall_time_s"],
                 "cause": error.get("cause", "")[:80]})
    print(f"courant {courant}: exit {done.returncode}, front error {worst:.3f} up to T = {reached}, wall {summary['wall_time_s']:.1f} s",
          file=sys.stderr)
with open(out_csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
