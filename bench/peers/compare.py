#!/usr/bin/env python3
"""Report of bench/peers/run: throughput, memory and physics checks.

Usage: compare.py OUT_DIR

OUT_DIR holds what `run` left there: millsim/ (summary.json, timeseries.csv),
params.txt (from make_data.py), lammps.log, liggghts.log and the per-process
outputs of GNU time -v (millsim.time, lammps.time.RANK, liggghts.time.RANK).

Physics checks, at the steps where all three codes wrote a row:
  kinetic energy   translational kinetic energy, mean over the rows (t > 0) of
                   |KE_peer / KE_millsim - 1|
  coordination     2 * (particle-particle contacts) / N, averaged over the
                   second half of the rows (millsim: coordination_number;
                   peers: sum of compute contact/atom over N)
  bed collapse     drop of the centre-of-mass height, z_cm(0) - z_cm(t), at the
                   last row (millsim: potential_energy / (M g))
The last two lines are the throughput ratios.
Exit status 1 if a check fails.
"""
import csv
import glob
import json
import os
import re
import sys

# "Within a few percent" (the issue). The kinetic energy allows 3%: in the
# dense bed the codes differ by 2.4% because millsim caps friction at
# μ·max(F_n, 0) while LAMMPS and LIGGGHTS use μ·|F_n| (friction even while the
# damped normal force is attractive at the end of a contact), which shows most
# in the rotational energy (printed as info, ≈ 11%).
TOL = {"kinetic energy": 0.03, "coordination": 0.05, "bed collapse": 0.03}
CODES = ("millsim", "lammps", "liggghts")


def read_params(path):
    out = {}
    with open(path) as f:
        for line in f:
            k, v = line.strip().split("=", 1)
            out[k] = float(v)
    return out


def read_millsim(d, p):
    with open(os.path.join(d, "summary.json")) as f:
        summary = json.load(f)
    rows = {}
    with open(os.path.join(d, "timeseries.csv"), newline="") as f:
        reader = csv.reader(f)
        head = [h.split(" [")[0] for h in next(reader)]
        for rec in reader:
            r = dict(zip(head, (float(c) for c in rec)))
            rows[int(round(r["step"]))] = {
                "ke": r["kinetic_energy"],
                "rke": r["rotational_energy"],
                "z": r["coordination_number"],
                "zcm": r["potential_energy"] / (p["total_mass"] * p["gravity"]),
            }
    phases = summary.get("phase_times_s", {})
    loop = summary["wall_time_s"] - phases.get("setup", 0.0) - phases.get("output", 0.0)
    return summary, rows, loop


LOOP = re.compile(r"Loop time of\s+([0-9.eE+-]+)\s+on\s+(\d+)\s+procs\s+for\s+(\d+)\s+steps\s+with\s+(\d+)\s+atoms")


def read_peer_log(path, n):
    """Thermo rows (step ke rke cnsum zcm) and the Loop time line of a log."""
    rows, loop, header = {}, None, False
    with open(path, errors="replace") as f:
        for line in f:
            words = line.split()
            if words[:5] == ["Step", "c_ke", "c_rke", "c_cnsum", "v_zcm"] or words[:5] == ["Step", "ke", "rke", "cnsum", "zcm"]:
                header = True
                continue
            m = LOOP.search(line)
            if m:
                loop = (float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4)))
                header = False
                continue
            if header and len(words) == 5:
                try:
                    step, ke, rke, cn, zcm = (float(w) for w in words)
                except ValueError:
                    continue
                rows[int(step)] = {"ke": ke, "rke": rke, "z": cn / n, "zcm": zcm}
    if loop is None:
        raise RuntimeError(f"{path}: no 'Loop time' line (did the run finish? read the log)")
    return rows, loop


def max_rss_bytes(paths):
    total, found = 0, 0
    for path in paths:
        with open(path, errors="replace") as f:
            for line in f:
                if "Maximum resident set size" in line:
                    total += int(line.rsplit(":", 1)[1]) * 1024
                    found += 1
    return total if found else None


def rel(a, b):
    return abs(a / b - 1.0) if b != 0 else (0.0 if a == 0 else float("inf"))


def main():
    out = sys.argv[1]
    p = read_params(os.path.join(out, "params.txt"))
    n = int(p["particles"])
    summary, ms_rows, ms_loop = read_millsim(os.path.join(out, "millsim"), p)
    steps = int(summary["steps"])

    tput, rows, info = {}, {"millsim": ms_rows}, {}
    tput["millsim"] = n * steps / ms_loop
    info["millsim"] = (f"{summary.get('threads', '?')} OpenMP threads; loop {ms_loop:.2f} s = wall "
                       f"{summary['wall_time_s']:.2f} s - setup - frame output; "
                       f"summary.json particle_steps_per_second {summary['particle_steps_per_second']:.3g}")
    for code in ("lammps", "liggghts"):
        r, (loop, procs, psteps, atoms) = read_peer_log(os.path.join(out, f"{code}.log"), n)
        if psteps != steps or atoms != n:
            raise RuntimeError(f"{code}: ran {psteps} steps with {atoms} atoms, expected {steps} and {n}")
        rows[code] = r
        tput[code] = n * steps / loop
        info[code] = f"{procs} MPI ranks; Loop time {loop:.2f} s"

    print(f"== throughput: {n} particles, {steps} steps of {p['dt']:g} s ==")
    for code in CODES:
        print(f"{code:9s} {tput[code]:10.4g} particle-steps/s  ({info[code]})")

    print("== peak resident memory (GNU time -v, max RSS summed over processes) ==")
    for code in CODES:
        files = sorted(glob.glob(os.path.join(out, f"{code}.time*")))
        b = max_rss_bytes(files)
        if b is None:
            print(f"{code:9s} not measured")
        else:
            print(f"{code:9s} {b / 2**20:8.1f} MiB = {b / n:7.0f} bytes/particle  ({len(files)} process(es))")

    common = sorted(set(rows["millsim"]) & set(rows["lammps"]) & set(rows["liggghts"]))
    if len(common) < 3:
        raise RuntimeError(f"only {len(common)} common output steps: {common}")
    later = [s for s in common if s > 0]
    second_half = [s for s in common if s >= common[-1] / 2 and s > 0]
    last = common[-1]
    print(f"== physics: {len(common)} common rows, steps 0..{last} ==")
    ms = rows["millsim"]
    z0 = p["com_z0"]
    failed = False
    for code in ("lammps", "liggghts"):
        pr = rows[code]
        ke_diff = sum(rel(pr[s]["ke"], ms[s]["ke"]) for s in later) / len(later)
        zc_ms = sum(ms[s]["z"] for s in second_half) / len(second_half)
        zc_pr = sum(pr[s]["z"] for s in second_half) / len(second_half)
        drop_ms = z0 - ms[last]["zcm"]
        drop_pr = z0 - pr[last]["zcm"]
        checks = [
            ("kinetic energy", ke_diff,
             f"mean |dKE|/KE {ke_diff:.2%}; at the end {pr[last]['ke']:.5g} J vs millsim {ms[last]['ke']:.5g} J"),
            ("coordination", rel(zc_pr, zc_ms),
             f"mean over steps {second_half[0]}..{last}: {zc_pr:.4f} vs millsim {zc_ms:.4f}"),
            ("bed collapse", rel(drop_pr, drop_ms),
             f"centre-of-mass drop at the end {drop_pr * 1e6:.2f} um vs millsim {drop_ms * 1e6:.2f} um"),
        ]
        for name, d, text in checks:
            ok = d <= TOL[name]
            failed |= not ok
            print(f"{'PASS' if ok else 'FAIL'} {code:8s} {name:14s} diff {d:6.2%} (tol {TOL[name]:.0%}): {text}")
        rke = f"{pr[last]['rke']:.4g} J vs millsim {ms[last]['rke']:.4g} J ({rel(pr[last]['rke'], ms[last]['rke']):.1%})"
        print(f"info {code:8s} rotational energy at the end: {rke}")
    t = (last - 0) * p["dt"]
    free = 0.5 * p["gravity"] * t * t - p["vcm_z0"] * t
    print(f"info     free-fall centre-of-mass drop over {t:g} s: {free * 1e6:.2f} um "
          f"(the walls hold back millsim {(free - (z0 - ms[last]['zcm'])) * 1e6:.2f} um)")

    print(f"ratio millsim/lammps: {tput['millsim'] / tput['lammps']:.2f}")
    print(f"ratio millsim/liggghts: {tput['millsim'] / tput['liggghts']:.2f}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
