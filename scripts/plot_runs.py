#!/usr/bin/env python3
"""Plots of one or more millsim run directories, as PNG files (run through scripts/plot).

Usage: scripts/plot RUN_DIR [RUN_DIR...] [--out DIR]

Writes into DIR (default: plots/ in the current directory):
  power.png          drive power against time, one curve per run, with the
                     steady-window mean of each
  spectrum.png       collision energy spectra (collisions per second per bin)
  wear_parts.png     Archard wear volume per part, runs side by side
  wear_casing.png    wear depth of the casing unrolled (angle × height),
                     last frame of the first run with a mill
  wear_discs.png     wear depth of the discs against radius (top faces)
  bead_speed.png     bead speed against distance from the axis, for the beads
                     at the heights of the discs, last frame of each run
  surge_front.png    fluid runs: the front (largest x of the fluid) over the
                     initial width a against T = t·√(2g/a), with Martin &
                     Moyce's dam-break points when the fluid started as an
                     a × 2a column (scenes/verify/dam_break.toml)
  residual_column.png  fluid runs: the fluid's height at its back wall (the
                     nodes on the initial fluid's x_min plane, from the
                     frames) over 2a against τ = t·√(g/a), with Martin &
                     Moyce's residual column for an a × 2a column
  fluid_volume.png   fluid runs: volume change against time
  fluid_sections.png mill fluid runs: fluid speed on the vertical section
                     through the axis (y = 0) and on horizontal sections at
                     the bottom and top discs' mid-height, last frame of the
                     first run with a mill and a fluid (the P1 field cut
                     exactly on the tetrahedra)
A plot whose data no run has (e.g. power without a mill) is skipped with a
note. Needs python3 with numpy, matplotlib and h5py (Debian packages).
"""
import argparse
import csv
import json
import math
import os
import sys

try:
    import numpy as np
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as missing:  # a clear message instead of a trace
    sys.exit(f"plot: {missing}; install python3-numpy, python3-matplotlib and python3-h5py")


def read_csv(path):
    """Columns by name (the unit in brackets dropped) as float arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = [h.split(" [")[0] for h in rows[0]]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float).reshape(-1, len(names))
    return {n: data[:, k] for k, n in enumerate(names)}


def finish(fig, ax, out, name, xlabel, ylabel, title, legend=True):
    """Labels, legend and the PNG file `name` in `out`."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if legend:
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=120)


def label(run):
    return os.path.basename(os.path.normpath(run))


def last_frame(run):
    """The last frame file of a run, opened (h5py.File), or None."""
    frames = os.path.join(run, "frames")
    if not os.path.isdir(frames):
        return None
    names = sorted(n for n in os.listdir(frames) if n.startswith("frame_") and n.endswith(".h5"))
    return h5py.File(os.path.join(frames, names[-1]), "r") if names else None


def plot_power(runs, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    drawn = False
    for run in runs:
        ts = read_csv(os.path.join(run, "timeseries.csv"))
        if "power" not in ts or not np.any(ts["power"]):
            continue
        summary = json.load(open(os.path.join(run, "summary.json")))
        # Each row holds the mean over the steps since the previous row, so
        # it is drawn as a level over that interval, not as a ramp to it.
        line, = ax.plot(ts["time"], ts["power"], drawstyle="steps-pre", label=label(run))
        if "power_W_mean" in summary:
            start, end = summary["power_window_s"]
            ax.hlines(summary["power_W_mean"], start, end, colors=line.get_color(), linestyles="--")
        drawn = True
    if not drawn:
        return "no run has drawn power yet (no turning part, or not turning before the last output)"
    finish(fig, ax, out, "power.png", "time [s]", "drive power [W] (mean per output interval)", "Power draw (dashed: mean over the steady window)")
    return None


def plot_spectrum(runs, out):
    runs = [r for r in runs if os.path.isfile(os.path.join(r, "spectrum.csv"))]
    if not runs:
        return "no run has particles (spectrum.csv)"
    fig, ax = plt.subplots(figsize=(7, 4))
    for run in runs:
        sp = read_csv(os.path.join(run, "spectrum.csv"))
        centre = np.sqrt(sp["energy_lower"] * sp["energy_upper"])
        keep = sp["collisions_per_second"] > 0
        ax.loglog(centre[keep], sp["collisions_per_second"][keep], marker=".", label=label(run))
    finish(fig, ax, out, "spectrum.png", "normal collision energy ½·m*·v_n² [J]", "collisions per second per bin", "Bead–bead contact energy spectrum")


def plot_wear_parts(runs, out):
    wear = {}
    for run in runs:
        summary = json.load(open(os.path.join(run, "summary.json")))
        if "wear" in summary:
            wear[label(run)] = summary["wear"]
    if not wear:
        return "no run has mesh parts"
    parts = list(next(iter(wear.values())).keys())
    fig, ax = plt.subplots(figsize=(max(6, len(parts) * 0.8), 4))
    width = 0.8 / len(wear)
    for k, (name, by_part) in enumerate(wear.items()):
        values = [by_part.get(p, {}).get("wear_volume_m3", 0) * 1e9 for p in parts]
        ax.bar(np.arange(len(parts)) + k * width, values, width, label=name)
    ax.set_xticks(np.arange(len(parts)) + 0.4 - width / 2)
    ax.set_xticklabels(parts, rotation=45, ha="right")
    ax.set_ylabel("Archard wear volume [mm³]")
    ax.set_title("Wear per part")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wear_parts.png"), dpi=120)
    return None


def binned_mean(x, y, bins):
    """Bin centres and the mean of y in each of `bins` equal bins of x (NaN where empty)."""
    edges = np.linspace(x.min(), x.max(), bins + 1)
    which = np.clip(np.digitize(x, edges) - 1, 0, bins - 1)
    mean = [y[which == k].mean() if np.any(which == k) else np.nan for k in range(bins)]
    return 0.5 * (edges[1:] + edges[:-1]), mean


def triangle_data(mesh):
    v = mesh["vertices"][()]
    t = mesh["triangles"][()]
    centre = v[t].mean(axis=1)
    return v, t, centre, mesh["wear_depth"][()]


def plot_wear_maps(runs, out):
    for run in runs:
        frame = last_frame(run)
        if frame is None or "meshes" not in frame or "wear_depth" not in frame["meshes"].get("casing", {}):
            continue  # no mill, or no media to wear it
        meshes = frame["meshes"]
        v, t, centre, depth = triangle_data(meshes["casing"])
        rho = np.hypot(centre[:, 0], centre[:, 1])
        wall = rho > 0.98 * rho.max()  # the cylinder, not the floor and lid
        # Unrolled: each wall triangle drawn in (angle, height); the ones
        # across the ±180° seam are moved to one side.
        angle = np.degrees(np.arctan2(v[:, 1], v[:, 0]))
        corners = angle[t[wall]]
        corners = np.where(corners.max(axis=1, keepdims=True) - corners > 180, corners + 360, corners)
        polygons = np.stack([corners, v[t[wall]][:, :, 2]], axis=-1)
        fig, ax = plt.subplots(figsize=(7, 5))
        from matplotlib.collections import PolyCollection
        sc = PolyCollection(polygons, array=depth[wall] * 1e9, cmap="inferno", edgecolors="none")
        ax.add_collection(sc)
        ax.set_xlim(polygons[:, :, 0].min(), polygons[:, :, 0].max())
        ax.set_ylim(v[:, 2].min(), v[:, 2].max())
        fig.colorbar(sc, label="wear depth [nm]")
        ax.set_xlabel("angle [°]")
        ax.set_ylabel("height [m]")
        ax.set_title(f"Casing wall unrolled, {label(run)}, t = {frame.attrs['time']:.3g} s")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "wear_casing.png"), dpi=120)

        fig, ax = plt.subplots(figsize=(7, 4))
        for name in sorted((n for n in meshes if n.startswith("disc_")), key=lambda n: int(n.split("_")[1])):
            v, t, centre, depth = triangle_data(meshes[name])
            normal = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
            top = normal[:, 2] > 0.9 * np.linalg.norm(normal, axis=1)
            rho = np.hypot(centre[top, 0], centre[top, 1])
            radius, mean = binned_mean(rho, depth[top] * 1e9, 11)
            ax.plot(radius, mean, marker="o", label=name)
        finish(fig, ax, out, "wear_discs.png", "distance from the axis [m]", "mean wear depth, top face [nm]", f"Disc wear against radius, {label(run)}")
        return None
    return "no run has a worn mill casing in its frames"


def plot_bead_speed(runs, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    drawn = False
    for run in runs:
        frame = last_frame(run)
        if frame is None or "meshes" not in frame or "particles" not in frame:
            continue
        discs = [frame["meshes"][n]["vertices"][()] for n in frame["meshes"] if n.startswith("disc_")]
        if not discs:
            continue
        x = frame["particles"]["position"][()]
        v = frame["particles"]["velocity"][()]
        at_disc = np.zeros(len(x), dtype=bool)
        for d in discs:
            at_disc |= (x[:, 2] >= d[:, 2].min()) & (x[:, 2] <= d[:, 2].max())
        if not np.any(at_disc):
            continue
        rho = np.hypot(x[at_disc, 0], x[at_disc, 1])
        speed = np.linalg.norm(v[at_disc], axis=1)
        radius, mean = binned_mean(rho, speed, 15)
        ax.plot(radius, mean, marker="o", label=f"{label(run)} ({at_disc.sum()} beads)")
        drawn = True
    if not drawn:
        return "no run has beads at disc height"
    finish(fig, ax, out, "bead_speed.png", "distance from the axis [m]", "mean bead speed [m/s]", "Bead speed at disc height (last frame)")
    return None


# Martin & Moyce (1952), surge front of an a × 2a column: T = t·√(2g/a),
# Z = x/a (../shared/reference/VALIDATION.md §5).
MARTIN_MOYCE_T = [0.41, 0.84, 1.19, 1.43, 1.63, 1.82, 1.97, 2.20, 2.32, 2.50, 2.64, 2.82, 2.96]
MARTIN_MOYCE_Z = [1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67]
# ... and the residual column H = h/(2a) at the back wall against τ = t·√(g/a).
MARTIN_MOYCE_TAU = [0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00]
MARTIN_MOYCE_H = [0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50]


def fluid_runs(runs, in_mill=False):
    """(run, summary's fluid block, timeseries) of the runs with a fluid: a
    box of fluid, or (in_mill) the fluid filling a mill."""
    found = []
    for run in runs:
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        if summary.get("fluid") and ("power_window_s" in summary) == in_mill:
            found.append((run, summary["fluid"], read_csv(os.path.join(run, "timeseries.csv"))))
    return found


def plot_surge_front(runs, out):
    """Front x_max − x_min(0) over the initial width a against T = t·√(2g/a);
    with Martin & Moyce's points when the column started a wide and 2a high."""
    found = fluid_runs(runs)
    if not found:
        return "no run has a box of fluid (a mill's fluid has no front or column)"
    fig, ax = plt.subplots(figsize=(7, 4.5))
    column = False
    for run, fluid, ts in found:
        x0, x1, _, _, z0, z1 = fluid["initial_extent_m"]
        a = x1 - x0
        column = column or abs((z1 - z0) / a - 2) < 0.01
        T = ts["time"] * math.sqrt(2 * 9.81 / a)
        keep = T <= 3.2
        ax.plot(T[keep], (ts["fluid_x_max"][keep] - x0) / a, label=f"{label(run)} (a = {a:g} m)")
    if column:
        ax.plot(MARTIN_MOYCE_T, MARTIN_MOYCE_Z, "ko", label="Martin & Moyce (1952)")
    finish(fig, ax, out, "surge_front.png", "T = t·√(2g/a)", "Z = front / a", "Dam break: surge front")


def frame_files(run):
    """The run's frame files in order (paths)."""
    frames = os.path.join(run, "frames")
    if not os.path.isdir(frames):
        return []
    return [os.path.join(frames, n) for n in sorted(os.listdir(frames)) if n.startswith("frame_") and n.endswith(".h5")]


def plot_residual_column(runs, out):
    """Height of the fluid at its back wall (the nodes on the plane x = x_min
    of the initial fluid, where the walls keep them) over twice the initial
    width, frame by frame, against τ = t·√(g/a): the residual column of
    Martin & Moyce when the fluid started as an a × 2a column."""
    found = fluid_runs(runs)
    if not found:
        return "no run has a box of fluid (a mill's fluid has no front or column)"
    fig, ax = plt.subplots(figsize=(7, 4.5))
    column, drawn = False, False
    for run, fluid, _ in found:
        x0, x1, _, _, z0, z1 = fluid["initial_extent_m"]
        a = x1 - x0
        column = column or abs((z1 - z0) / a - 2) < 0.01
        tau, height = [], []
        for path in frame_files(run):
            with h5py.File(path, "r") as frame:
                if "fluid/position" not in frame:
                    continue
                x = frame["fluid/position"][()]
                back = x[x[:, 0] < x0 + 1e-6 * a]
                if len(back):
                    tau.append(frame.attrs["time"] * math.sqrt(9.81 / a))
                    height.append((back[:, 2].max() - z0) / (2 * a))
        keep = [k for k, t in enumerate(tau) if t <= 2.1]
        if keep:
            ax.plot([tau[k] for k in keep], [height[k] for k in keep], "-", label=f"{label(run)} (a = {a:g} m)")
            drawn = True
    if not drawn:
        plt.close(fig)
        return "no fluid run has frames with nodes on its back wall"
    if column:
        ax.plot(MARTIN_MOYCE_TAU, MARTIN_MOYCE_H, "ko", label="Martin & Moyce (1952)")
    finish(fig, ax, out, "residual_column.png", "τ = t·√(g/a)", "H = height at the back wall / 2a", "Dam break: residual column")


def plot_fluid_volume(runs, out):
    found = fluid_runs(runs) + fluid_runs(runs, in_mill=True)
    if not found:
        return "no run has a fluid"
    fig, ax = plt.subplots(figsize=(7, 4))
    for run, _, ts in found:
        ax.plot(ts["time"], 100 * ts["fluid_volume_change"], label=label(run))
    ax.axhline(-0.5, color="grey", linestyle=":", label="±0.5% (issue bound)")
    ax.axhline(0.5, color="grey", linestyle=":")
    finish(fig, ax, out, "fluid_volume.png", "time [s]", "fluid volume change [%]", "Fluid volume against its initial value")


def plane_section(x, tetrahedra, values, normal, offset):
    """The P1 field `values` (per node) cut by the plane normal·x = offset on
    the tetrahedra: (points (k, 3), values (k,), triangles (m, 3))."""
    d = x @ normal - offset
    dt = d[tetrahedra]
    positive = dt > 0
    count = positive.sum(axis=1)
    points, cut_values, triangles = [], [], []
    for t, n in zip(tetrahedra[(count > 0) & (count < 4)], count[(count > 0) & (count < 4)]):
        up = [a for a in t if d[a] > 0]
        down = [a for a in t if d[a] <= 0]
        def crossing(a, b):
            w = d[a] / (d[a] - d[b])
            return x[a] + w * (x[b] - x[a]), values[a] + w * (values[b] - values[a])
        if n == 1 or n == 3:
            single, others = (up[0], down) if n == 1 else (down[0], up)
            cut = [crossing(single, o) for o in others]
        else:  # a quadrilateral, in order around it
            cut = [crossing(up[0], down[0]), crossing(up[0], down[1]), crossing(up[1], down[1]), crossing(up[1], down[0])]
        first = len(points)
        for p, v in cut:
            points.append(p)
            cut_values.append(v)
        triangles.append([first, first + 1, first + 2])
        if len(cut) == 4:
            triangles.append([first, first + 2, first + 3])
    return np.array(points).reshape(-1, 3), np.array(cut_values), np.array(triangles, dtype=int).reshape(-1, 3)


def plot_fluid_sections(runs, out):
    import tomllib
    import matplotlib.tri as mtri
    found = fluid_runs(runs, in_mill=True)
    if not found:
        return "no run has a fluid in a mill"
    run = found[0][0]
    frames = frame_files(run)
    if not frames:
        return f"{run} has no frames"
    with open(os.path.join(run, "scene.toml"), "rb") as f:
        mill = tomllib.load(f)["mill"]
    with h5py.File(frames[-1], "r") as frame:
        x = frame["fluid/position"][()]
        tetrahedra = frame["fluid/tetrahedra"][()].astype(int)
        speed = np.linalg.norm(frame["fluid/velocity"][()], axis=1)
        time = frame.attrs.get("time", None)
    base = np.array(mill.get("base_center", [0.0, 0.0, 0.0]))
    x = x - base
    mid = [mill["bottom_clearance"] + k * mill["disc_spacing"] + mill["disc_thickness"] / 2
           for k in sorted({0, mill["disc_count"] - 1})]
    top = speed.max() if speed.size else 1.0
    tall = mill["chamber_height"] / mill["chamber_diameter"]  # the vertical section's aspect
    fig, axes = plt.subplots(1, 1 + len(mid), figsize=(4.5 + 4.5 * len(mid), 3 + 4 * min(tall, 2.5)), layout="constrained")
    sections = [("vertical section y = 0", np.array([0.0, 1.0, 0.0]), 0.0, (0, 2), "x [m]", "z [m]")]
    sections += [(f"z = {z * 1000:.0f} mm (disc {k} mid-height)", np.array([0.0, 0.0, 1.0]), z, (0, 1), "x [m]", "y [m]")
                 for k, z in zip(sorted({1, mill["disc_count"]}), mid)]
    for ax, (title, normal, offset, (i, j), xl, yl) in zip(np.atleast_1d(axes), sections):
        points, values, triangles = plane_section(x, tetrahedra, speed, normal, offset)
        if len(triangles) == 0:
            ax.set_title(title + ": no fluid")
            continue
        shading = ax.tripcolor(mtri.Triangulation(points[:, i], points[:, j], triangles), values, shading="gouraud",
                               cmap="viridis", vmin=0, vmax=top)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
    fig.colorbar(shading, ax=np.atleast_1d(axes).tolist(), label="fluid speed [m/s]", shrink=0.8)
    when = f" at t = {float(np.ravel(time)[0]):.3g} s" if time is not None else ""
    fig.suptitle(f"{label(run)}: fluid speed{when}")
    fig.savefig(os.path.join(out, "fluid_sections.png"), dpi=120)


def main():
    parser = argparse.ArgumentParser(prog="scripts/plot", description="Plot millsim run directories as PNG files.")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR")
    parser.add_argument("--out", default="plots", help="folder for the PNG files (default: plots)")
    args = parser.parse_args()
    for run in args.runs:
        if not os.path.isdir(run):
            print(f"plot: {run}: no such directory (expected a millsim run directory)", file=sys.stderr)
            sys.exit(2)
        for needed in ("summary.json", "timeseries.csv"):
            if not os.path.isfile(os.path.join(run, needed)):
                print(f"plot: {run}: no {needed} (not a millsim run directory?)", file=sys.stderr)
                sys.exit(2)
    os.makedirs(args.out, exist_ok=True)
    for name, make in (("power", plot_power), ("spectrum", plot_spectrum), ("wear per part", plot_wear_parts),
                       ("wear maps", plot_wear_maps), ("bead speed", plot_bead_speed), ("surge front", plot_surge_front),
                       ("residual column", plot_residual_column), ("fluid volume", plot_fluid_volume),
                       ("fluid sections", plot_fluid_sections)):
        skipped = make(args.runs, args.out)
        plt.close("all")
        if skipped:
            print(f"plot: {name} skipped: {skipped}", file=sys.stderr)
    print(os.path.abspath(args.out))


if __name__ == "__main__":
    main()
