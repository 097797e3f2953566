#!/usr/bin/env python3
"""Line plots of one fishrl-flow run: python3 plot_flow.py OUT_DIR.

Reads the CSVs fishrl-flow wrote in OUT_DIR and writes
  wake_profiles.png    time-mean u(y) on the lines 1L, 2L, 3L behind the tail (paper fig. "iteration" b1)
  energy_per_link.png  energy rate the flow gives each link, y and rotation parts, over the last period,
                       period means dashed, and the period's energy per link and part (fig. "ana" b)
  midline.png          midline snapshots over the last period and theta_1..3, y over time (fig. "pareto" b2, b3)
Plots only: every number is in the CSVs (see docs/flow-analysis.md).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LINK_COLOURS = ["tab:blue", "tab:orange", "tab:green"]


def read(out, name):
    return np.genfromtxt(os.path.join(out, name), delimiter=",", names=True, dtype=None, encoding="utf-8")


def wake(out):
    d = read(out, "wake_profiles.csv")
    cols = [c for c in d.dtype.names if c.startswith("u_")]
    fig, axes = plt.subplots(1, len(cols), figsize=(3.2 * len(cols), 4), sharey=True, squeeze=False)
    for ax, c in zip(axes[0], cols):
        ax.plot(d[c], d["y_rel"], color="k")
        ax.axvline(1.0, color="grey", ls="--", lw=0.8)
        ax.set_title(c[2:] + " behind the tail")
        ax.set_xlabel(r"$\overline{u}/U$")
    axes[0][0].set_ylabel(r"$(y - y_c)/L^*$")
    fig.suptitle("time-mean streamwise velocity over the last period")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wake_profiles.png"), dpi=120)
    plt.close(fig)


def energy(out):
    d = read(out, "energy_per_link.csv")
    per = read(out, "energy_per_link_period.csv")
    t = d["t"] - d["t"][0]
    span = t[-1] + (t[1] - t[0] if len(t) > 1 else 1.0)
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, part, title in [(axes[0], "y", "translation (y)"), (axes[1], "rot", "rotation (z)")]:
        for k in range(1, 4):
            v = d["dWdt_%s_%d" % (part, k)]
            ax.plot(t / span, v, color=LINK_COLOURS[k - 1], label="link %d" % k)
            ax.axhline(v.mean(), color=LINK_COLOURS[k - 1], ls="--", lw=0.8)
        ax.axhline(0, color="grey", lw=0.5)
        ax.set_xlabel(r"$(t - t_0)/T$")
        ax.set_ylabel(r"$dW/dt = -P$  (flow $\rightarrow$ link, $\rho U^3 L^*$)")
        ax.set_title(title)
        ax.legend(fontsize=8)
    parts = ["x", "y", "rot", "total"]
    width = 0.2
    for k in range(1, 4):
        vals = [float(per["energy"][(per["link"] == str(k)) & (per["part"] == p)][0]) for p in parts]
        axes[2].bar(np.arange(len(parts)) + (k - 2) * width, vals, width, color=LINK_COLOURS[k - 1],
                    label="link %d" % k)
    axes[2].axhline(0, color="grey", lw=0.5)
    axes[2].set_xticks(np.arange(len(parts)), parts)
    axes[2].set_ylabel(r"$W = -\int P\,dt$ over the period ($\rho U^2 L^{*2}$)")
    axes[2].set_title("energy the flow gives each link")
    axes[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy_per_link.png"), dpi=120)
    plt.close(fig)


def midline(out):
    m = read(out, "midline.csv")
    mo = read(out, "motion.csv")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4), gridspec_kw={"width_ratios": [1, 1.3]})
    ax = axes[0]
    steps = np.unique(m["step"])
    cmap = plt.get_cmap("viridis")
    for i, s in enumerate(steps):
        sel = m["step"] == s
        ax.plot(m["x_rel"][sel], m["y_rel"][sel], color=cmap(i / max(1, len(steps) - 1)), lw=0.8, alpha=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$(x - x_{joint 0})/L^*$")
    ax.set_ylabel(r"$(y - y_c)/L^*$")
    ax.set_title("midline over the last period (colour: time)")
    ax = axes[1]
    for k in range(1, 4):
        ax.plot(mo["t"], mo["theta_%d" % k], color=LINK_COLOURS[k - 1], label=r"$\theta_%d$ (rad)" % k)
    ax.plot(mo["t"], mo["y"], color="k", ls=":", label=r"$y$ ($L$)")
    win = mo["t"][mo["in_window"] == 1]
    if len(win):
        ax.axvspan(win[0], win[-1], color="grey", alpha=0.15, label="analysis window")
    ax.set_xlabel(r"episode time $tU/L^*$")
    ax.set_title("link angles and lateral position")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "midline.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_flow.py OUT_DIR")
    out = sys.argv[1]
    wake(out)
    energy(out)
    midline(out)


if __name__ == "__main__":
    main()
