#!/usr/bin/python3
"""plot_run.py — the paper's figure set (Kuljača et al. Figs. 3–16) from auv_offline CSV files.

Usage: plot_run.py <out_dir> <run.csv> [<run.csv> ...]
Each CSV is one controller's run (nn, pd, ct) of one scenario; columns are written by
sim_host/offline/CsvWriter.cpp: t_s, eta_d_<dof>, eta_<dof>, e_<dof>, tau_<dof> (requested, body frame),
tau_ach_<dof> (achieved by the thrusters), w_norm, v_norm, ...
Writes, per scenario: reference_<dof>.png (Figs. 3–8: reference and response of each controller),
error_<dof>.png (Figs. 9–14), forces.png (Fig. 15), moments.png (Fig. 16), weights.png (‖Ŵ‖_F, ‖V̂‖_F).
Uses Debian's python3-matplotlib (Agg backend, no display needed).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DOFS = ["x", "y", "z", "phi", "theta", "psi"]
UNITS = ["m", "m", "m", "rad", "rad", "rad"]
FIG_REF = {d: 3 + i for i, d in enumerate(DOFS)}
FIG_ERR = {d: 9 + i for i, d in enumerate(DOFS)}


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {k: [float(r[k]) for r in rows] for k in rows[0].keys()} if rows else {}
    label = os.path.splitext(os.path.basename(path))[0]
    return label, cols


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    out_dir = argv[1]
    os.makedirs(out_dir, exist_ok=True)
    runs = [load(p) for p in argv[2:]]
    runs = [(lab, c) for lab, c in runs if c]
    written = []

    def save(fig, name):
        path = os.path.join(out_dir, name)
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    for i, d in enumerate(DOFS):
        fig, ax = plt.subplots(figsize=(7, 3.2))
        t0 = runs[0][1]["t_s"]
        ax.plot(t0, runs[0][1][f"eta_d_{d}"], "k--", lw=1.2, label="reference")
        for lab, c in runs:
            ax.plot(c["t_s"], c[f"eta_{d}"], lw=0.9, label=lab)
        ax.set_title(f"Fig. {FIG_REF[d]} — reference {d}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{d} [{UNITS[i]}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, f"reference_{d}.png")

        fig, ax = plt.subplots(figsize=(7, 3.2))
        for lab, c in runs:
            ax.plot(c["t_s"], c[f"e_{d}"], lw=0.9, label=lab)
        ax.set_title(f"Fig. {FIG_ERR[d]} — error {d}")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"e_{d} [{UNITS[i]}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, f"error_{d}.png")

    for name, fig_no, comps, unit in (("forces", 15, ["X", "Y", "Z"], "N"), ("moments", 16, ["K", "M", "N"], "N m")):
        fig, axes = plt.subplots(3, 1, figsize=(7, 6.5), sharex=True)
        for ax, comp, idx in zip(axes, comps, range(3) if name == "forces" else range(3, 6)):
            for lab, c in runs:
                ax.plot(c["t_s"], c[f"tau_ach_{idx}"], lw=0.8, label=lab)
            ax.set_ylabel(f"{comp} [{unit}]")
            ax.grid(True, alpha=0.3)
        axes[0].set_title(f"Fig. {fig_no} — control inputs, {name} (achieved by the thrusters, body frame)")
        axes[0].legend(fontsize=8)
        axes[-1].set_xlabel("t [s]")
        save(fig, f"{name}.png")

    nn = [(lab, c) for lab, c in runs if "w_norm" in c and max(c["w_norm"]) > 0.0]
    if nn:
        fig, ax = plt.subplots(figsize=(7, 3.2))
        for lab, c in nn:
            ax.plot(c["t_s"], c["w_norm"], lw=0.9, label=f"{lab} ‖W‖_F")
            ax.plot(c["t_s"], c["v_norm"], lw=0.9, label=f"{lab} ‖V‖_F")
        ax.set_title("NN weight norms")
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, "weights.png")

    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
