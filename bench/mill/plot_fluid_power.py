"""Power the agitator puts into the fluid against time, one line per run
of bench/mill/fluid_power_study (its --csv files in DIR: water.csv,
slurry.csv), water and slurry side by side.

Usage: plot_fluid_power.py DIR OUT.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def runs(path):
    by_speed = defaultdict(lambda: ([], []))
    with open(path) as f:
        for row in csv.DictReader(f):
            t, p = by_speed[row["rpm"]]
            t.append(float(row["time_s"]))
            p.append(float(row["power_W"]))
    return by_speed


def main():
    directory, out = sys.argv[1], sys.argv[2]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharex=True)
    for ax, fluid in zip(axes, ("water", "slurry")):
        for rpm, (t, p) in sorted(runs(f"{directory}/{fluid}.csv").items(), key=lambda item: float(item[0])):
            ax.plot(t, p, label=f"{float(rpm):g} rpm")
        ax.axvline(0.5, color="grey", lw=0.8, ls=":")  # the end of the speed ramp
        ax.axvspan(0.75, 1.0, color="grey", alpha=0.1)  # the averaging window
        ax.set_title(f"{fluid}, reduced HIG5 (2 discs), fluid only")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("power into the fluid [W]")
        ax.legend()
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
