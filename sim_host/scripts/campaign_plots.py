#!/usr/bin/python3
"""campaign_plots.py — the plots of a Monte-Carlo campaign (docs/campaign.md §5) from its campaign.csv.

Usage: campaign_plots.py <campaign.csv> <out_dir> [--map-x COLUMN --map-y COLUMN]
campaign.csv is written by `auv_campaign summary` (sim_host/campaign/CampaignTable.cpp): one row per draw,
the drawn values and, per controller (nn, pd, ct), <c>_rms_<dof>, <c>_diverged, ...
Writes:
  ratio_per_dof.png — per DOF the distribution of the nn/pd RMS ratio (log scale; < 1: NN better), over the
                      draws in which neither diverged, with the median, p95 and the share of draws NN wins;
  ratio_map.png     — the worst ratio of each draw (largest over the DOFs) over the two drawn quantities
                      given (auv_campaign picks the two with the strongest rank correlation with it),
                      draws where NN diverged marked ×, where PD diverged marked +.
Uses Debian's python3-matplotlib (Agg backend, no display needed).
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DOFS = ["x", "y", "z", "roll", "pitch", "yaw"]


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def percentile(values, q):
    """Type 7 (linear between order statistics), as auv_campaign's summary."""
    v = sorted(x for x in values if math.isfinite(x))
    if not v:
        return math.nan
    h = q * (len(v) - 1)
    lo = math.floor(h)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (h - lo) * (v[hi] - v[lo])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("out_dir")
    ap.add_argument("--map-x")
    ap.add_argument("--map-y")
    args = ap.parse_args()

    with open(args.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    os.makedirs(args.out_dir, exist_ok=True)
    nn_div = [r["nn_diverged"] == "1" for r in rows]
    pd_div = [r["pd_diverged"] == "1" for r in rows]

    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    worst = [-math.inf] * len(rows)
    for k, dof in enumerate(DOFS):
        ratios = []
        wins = 0
        for i, r in enumerate(rows):
            nn = number(r["nn_rms_" + dof])
            pd = number(r["pd_rms_" + dof])
            if not nn_div[i] and not pd_div[i] and pd > 0.0:
                ratios.append(nn / pd)
                worst[i] = max(worst[i], nn / pd)
            if not nn_div[i] and (pd_div[i] or nn < pd):
                wins += 1
        ax = axes[k // 3][k % 3]
        positive = [x for x in ratios if x > 0.0]
        if positive:
            lo = math.log10(min(positive))
            hi = math.log10(max(positive))
            if hi - lo < 1e-6:
                lo, hi = lo - 0.05, hi + 0.05
            bins = [10 ** (lo + (hi - lo) * j / 30.0) for j in range(31)]
            ax.hist(positive, bins=bins, color="tab:blue", alpha=0.8)
            ax.set_xscale("log")
        ax.axvline(1.0, color="k", lw=1.0, ls="--")
        med = percentile(ratios, 0.5)
        p95 = percentile(ratios, 0.95)
        if math.isfinite(med):
            ax.axvline(med, color="tab:green", lw=1.2, label=f"median {med:.3g}")
            ax.axvline(p95, color="tab:red", lw=1.2, label=f"p95 {p95:.3g}")
            ax.legend(fontsize=8, loc="upper right")
        share = 100.0 * wins / len(rows) if rows else 0.0
        ax.set_title(f"{dof}: NN beats PD in {share:.0f} % of {len(rows)}", fontsize=10)
        ax.set_xlabel("nn/pd RMS ratio")
        ax.set_ylabel("draws")
    fig.suptitle("nn/pd RMS ratio per DOF after the transient (< 1: NN better)")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "ratio_per_dof.png"), dpi=110)
    plt.close(fig)

    if args.map_x and args.map_y:
        fig, ax = plt.subplots(figsize=(7.5, 6))
        # A column with few values (fault: 0/1) gets a small fixed spread so the points do not stack.
        jitter = {}
        for col in (args.map_x, args.map_y):
            values = {number(r[col]) for r in rows}
            span = (max(values) - min(values)) if values else 0.0
            jitter[col] = 0.15 * (span or 1.0) if len(values) <= 3 else 0.0
        xs, ys, cs = [], [], []
        for i, r in enumerate(rows):
            spread = (i * 0.6180339887498949) % 1.0 - 0.5  # golden-ratio sequence: deterministic
            x = number(r[args.map_x]) + jitter[args.map_x] * spread
            y = number(r[args.map_y]) + jitter[args.map_y] * spread
            if nn_div[i] and not pd_div[i]:
                ax.scatter([x], [y], marker="x", color="red", s=50, zorder=3)
            elif pd_div[i]:
                ax.scatter([x], [y], marker="+", color="black", s=60, zorder=3)
            elif worst[i] > 0.0:
                xs.append(x)
                ys.append(y)
                cs.append(math.log10(worst[i]))
        if cs:
            sc = ax.scatter(xs, ys, c=cs, cmap="coolwarm", vmin=-max(abs(c) for c in cs),
                            vmax=max(abs(c) for c in cs), s=30, edgecolors="none")
            fig.colorbar(sc, ax=ax, label="log10 worst nn/pd ratio over the DOFs (> 0: PD better)")
        ax.scatter([], [], marker="x", color="red", label="NN diverged")
        ax.scatter([], [], marker="+", color="black", label="PD diverged")
        ax.legend(fontsize=8, loc="best")
        ax.set_xlabel(args.map_x)
        ax.set_ylabel(args.map_y)
        ax.set_title("worst ratio and divergence over the two quantities that matter most")
        fig.tight_layout()
        fig.savefig(os.path.join(args.out_dir, "ratio_map.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
