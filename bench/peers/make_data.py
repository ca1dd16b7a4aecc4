#!/usr/bin/env python3
"""Turn frame 0 of a millsim run into a LAMMPS/LIGGGHTS data file.

Usage: make_data.py RUN_DIR DATA_OUT PARAMS_OUT

RUN_DIR is a millsim output directory: its results.h5 gives the particles of
frame 0 (t = 0) and its scene.toml (the resolved scene, every default filled
in) the contact law, time step, gravity and box, so the peers always get the
parameters millsim actually ran with.

Writes
  DATA_OUT   atom_style sphere data file (SI units): the Atoms section holds
             "id type diameter density x y z", the Velocities section
             "id vx vy vz wx wy wz". Atom ids are millsim's id + 1 (LAMMPS
             ids start at 1). All beads are type 1; the file declares 2 atom
             types so that LIGGGHTS can give the walls type 2 (their own
             damping coefficient, see below).
  PARAMS_OUT one "name=value" line per parameter (shell syntax), for the
             run script: stiffnesses, damping rates, friction, skin, box,
             gravity, time step, and a few totals used by compare.py.

Damping. millsim damps every contact with c_n = 2 zeta sqrt(k_n m_eff), m_eff
computed per pair (m1 m2/(m1+m2), or m for a wall contact). LAMMPS
(gran/hooke/history, wall/gran) and LIGGGHTS (hooke/stiffness without
absolute_damping) instead take a rate gamma_n [1/s] and use c_n = m_eff gamma_n
with one gamma_n for all pairs. We choose
    gamma_n(pair) = 2 zeta sqrt(k_n / m_eff_mean),  m_eff_mean = m_mean / 2
    gamma_n(wall) = 2 zeta sqrt(k_n / m_mean)
(m_mean = mean bead mass), i.e. the damping of two beads of the mean mass, and
of one mean bead against a wall. This equals millsim's per-pair damping
exactly only for equal beads: for a pair of effective mass m_eff the peers'
c_n is millsim's times sqrt(m_eff / m_eff_mean) (for this scene's 2-3 mm
beads, between about 0.7 and 1.3).
"""
import argparse
import math
import os
import sys
import tomllib

import h5py
import numpy as np


def fail(msg):
    sys.exit(f"make_data.py: {msg}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("data_out")
    ap.add_argument("params_out")
    a = ap.parse_args()

    with open(os.path.join(a.run_dir, "scene.toml"), "rb") as f:
        scene = tomllib.load(f)
    contact = scene["contact"]
    mats = scene["materials"]
    bead_name = scene["particles"]["material"]
    wall_name = scene["domain"]["wall_material"]

    def pair(a, b):
        # millsim's rule: the mean of the two materials' values, unless a
        # [pairs.NAME] table names this pair.
        keys = ("sliding_friction", "rolling_friction", "damping_ratio")
        values = {k: 0.5 * (float(mats[a][k]) + float(mats[b][k])) for k in keys}
        for table in scene.get("pairs", {}).values():
            if sorted(table.get("materials", [])) == sorted([a, b]):
                values.update({k: float(table[k]) for k in keys if k in table})
        return values

    pp = pair(bead_name, bead_name)
    pw = pair(bead_name, wall_name)
    if pp["rolling_friction"] != 0 or pw["rolling_friction"] != 0 or contact["tangential_damping_ratio"] != 0:
        fail("rolling friction and tangential damping must be 0 for this comparison")
    kn = float(contact["normal_stiffness"])
    kt = kn * float(contact["tangential_stiffness_ratio"])
    lower = [float(c) for c in scene["domain"]["lower"]]
    upper = [float(c) for c in scene["domain"]["upper"]]
    gvec = [float(c) for c in scene["simulation"]["gravity"]]
    gmag = math.sqrt(sum(c * c for c in gvec))

    with h5py.File(os.path.join(a.run_dir, "results.h5"), "r") as f:
        g = f["frames/000000/particles"]
        x = np.asarray(g["position"][:], dtype=np.float64)
        v = np.asarray(g["velocity"][:], dtype=np.float64)
        r = np.asarray(g["radius"][:], dtype=np.float64)
        m = np.asarray(g["mass"][:], dtype=np.float64)
        ids = np.asarray(g["id"][:], dtype=np.int64)
    n = len(r)
    rho = m / (4.0 / 3.0 * math.pi * r**3)  # atom_style sphere takes a density, not a mass

    with open(a.data_out, "w") as out:
        out.write("millsim frame 0 (SI units)\n\n")
        out.write(f"{n} atoms\n2 atom types\n\n")
        for axis, lo, hi in zip("xyz", lower, upper):
            out.write(f"{lo!r} {hi!r} {axis}lo {axis}hi\n")
        out.write("\nAtoms # sphere\n\n")
        rows = np.column_stack([ids + 1, np.ones(n), 2.0 * r, rho, x])
        np.savetxt(out, rows, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g", "%.17g"])
        out.write("\nVelocities\n\n")
        rows = np.column_stack([ids + 1, v, np.zeros((n, 3))])
        np.savetxt(out, rows, fmt=["%d"] + ["%.17g"] * 6)

    m_mean = float(m.mean())
    meff_mean = 0.5 * m_mean  # two beads of the mean mass
    params = {
        "particles": n,
        "total_mass": float(m.sum()),
        "mass_mean": m_mean,
        "com_z0": float((m * x[:, 2]).sum() / m.sum()),
        "vcm_z0": float((m * v[:, 2]).sum() / m.sum()),
        "dt": float(scene["simulation"]["time_step"]),
        "kn": kn,
        "kt": kt,
        "mu_pair": pp["sliding_friction"],
        "mu_wall": pw["sliding_friction"],
        "zeta_pair": pp["damping_ratio"],
        "zeta_wall": pw["damping_ratio"],
        "gamman_pair": 2.0 * pp["damping_ratio"] * math.sqrt(kn / meff_mean),
        "gamman_wall": 2.0 * pw["damping_ratio"] * math.sqrt(kn / m_mean),
        # millsim's neighbour skin: skin_ratio times the largest radius
        "skin": float(contact["skin_ratio"]) * float(r.max()),
        "gravity": gmag,
        "gx": gvec[0] / gmag if gmag > 0 else 0.0,
        "gy": gvec[1] / gmag if gmag > 0 else 0.0,
        "gz": gvec[2] / gmag if gmag > 0 else -1.0,
        "xlo": lower[0], "ylo": lower[1], "zlo": lower[2],
        "xhi": upper[0], "yhi": upper[1], "zhi": upper[2],
    }
    with open(a.params_out, "w") as out:
        for k, val in params.items():
            out.write(f"{k}={val!r}\n")


if __name__ == "__main__":
    main()
