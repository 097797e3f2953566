#!/usr/bin/env python3
"""Figures of a fishrl study (matplotlib, Agg): the plotting helper of `deploy/run-study.sh` and the pipeline.

  plot_study.py STUDY_DIR [--out DIR]

STUDY_DIR holds run directories, either directly (one run: STUDY_DIR/episodes.csv) or as
STUDY_DIR/<config>/seed<k>/ (a study). Each run dir has episodes.csv (one row per accepted episode, with the
physics columns ct, cl, cp, eta, st), and may have gaits.csv (gait search) and summary.json (evaluations).

Writes training_curves.png (paper figure "iteration" a: reward, C_T and eta against PPO episodes, mean with a
min-max band over seeds, one line per config) and pareto.png (figure "pareto" a: the trig gaits' (C_T, eta),
their Pareto front, and the DRL policies' deterministic evaluations over it).
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(row, key, default=math.nan):
    try:
        v = float(row.get(key, ""))
        return v if math.isfinite(v) else default
    except ValueError:
        return default


def find_runs(root):
    """{config name: [run dirs]}: a run dir is any directory holding episodes.csv."""
    runs = {}
    for dirpath, _, files in os.walk(root):
        if "episodes.csv" in files:
            rel = os.path.relpath(dirpath, root)
            parts = rel.split(os.sep)
            name = parts[0] if rel != "." else os.path.basename(os.path.abspath(root))
            if len(parts) >= 2 and parts[-1].startswith("seed"):
                name = os.sep.join(parts[:-1])
            runs.setdefault(name, []).append(dirpath)
    return dict(sorted(runs.items()))


def smooth(xs, w):
    out, acc = [], []
    for x in xs:
        acc.append(x)
        if len(acc) > w:
            acc.pop(0)
        good = [a for a in acc if math.isfinite(a)]
        out.append(sum(good) / len(good) if good else math.nan)
    return out


def training_curves(runs, out, window):
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    keys = [("return", "episode reward"), ("ct", "$C_T$"), ("eta", "efficiency $\\eta$")]
    any_line = False
    for name, dirs in runs.items():
        series = {k: [] for k, _ in keys}
        for d in dirs:
            rows = [r for r in read_csv(os.path.join(d, "episodes.csv")) if r.get("tag") == "ppo"]
            rows.sort(key=lambda r: int(r["episode_id"]))
            for k, _ in keys:
                series[k].append(smooth([num(r, k) for r in rows], window))
        n = min((len(s) for s in series["return"]), default=0)
        if n == 0:
            continue
        any_line = True
        x = list(range(1, n + 1))
        for ax, (k, label) in zip(axes, keys):
            cols = [[s[i] for s in series[k]] for i in range(n)]
            mean = [sum(c) / len(c) for c in cols]
            line, = ax.plot(x, mean, label=f"{name} ({len(dirs)} seeds)")
            if len(dirs) > 1:
                ax.fill_between(x, [min(c) for c in cols], [max(c) for c in cols], color=line.get_color(),
                                alpha=0.2)
            ax.set_xlabel("PPO episode")
            ax.set_ylabel(label)
    if not any_line:
        plt.close(fig)
        return None
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"training curves (moving mean over {window} episodes; band: min-max over seeds)")
    fig.tight_layout()
    path = os.path.join(out, "training_curves.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def episodes_to_positive_ct(runs, out, window):
    """Per run: the first PPO episode at which the moving mean of C_T over `window` episodes is > 0 (the paper:
    TPPO needs about 200 episodes). Writes episodes_to_positive_ct.csv; returns its path."""
    lines = ["config,run,episodes_to_positive_ct"]
    for name, dirs in runs.items():
        for d in dirs:
            rows = [r for r in read_csv(os.path.join(d, "episodes.csv")) if r.get("tag") == "ppo"]
            rows.sort(key=lambda r: int(r["episode_id"]))
            ct = smooth([num(r, "ct") for r in rows], window)
            first = next((i + 1 for i, c in enumerate(ct) if i + 1 >= window and c > 0), None)
            lines.append(f"{name},{os.path.relpath(d, out)},{first if first else 'never'}")
    path = os.path.join(out, "episodes_to_positive_ct.csv")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def pareto_front(points):
    """Non-dominated (ct, eta) among points with ct > 0 (eta of a drag-producing gait is meaningless)."""
    pts = sorted((p for p in points if p[0] > 0 and math.isfinite(p[1])), key=lambda p: (-p[0], -p[1]))
    front, best_eta = [], -math.inf
    for ct, eta in pts:
        if eta > best_eta:
            front.append((ct, eta))
            best_eta = eta
    return front


def pareto_plot(runs, root, out):
    gait_files = []
    for dirpath, _, files in os.walk(root):
        if "gaits.csv" in files:
            gait_files.append(os.path.join(dirpath, "gaits.csv"))
    gaits = []
    for g in gait_files[:1]:  # every run of a study searches the same gaits; plot one search
        gaits = [(num(r, "ct"), num(r, "eta")) for r in read_csv(g) if not r.get("early_stop")]
    evals = []
    for name, dirs in runs.items():
        for d in dirs:
            p = os.path.join(d, "summary.json")
            if os.path.exists(p):
                with open(p) as f:
                    s = json.load(f)
                e = s.get("final_eval") or {}
                if "ct" in e and "eta" in e:
                    evals.append((name, e["ct"], e["eta"]))
    if not gaits and not evals:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 5))
    if gaits:
        ax.scatter([g[0] for g in gaits], [g[1] for g in gaits], s=8, c="0.6", label="trig gaits")
        front = pareto_front(gaits)
        if front:
            ax.plot([p[0] for p in front], [p[1] for p in front], "k-", lw=1.2, label="Pareto front (trig)")
    for i, name in enumerate(sorted({e[0] for e in evals})):
        pts = [e for e in evals if e[0] == name]
        ax.scatter([p[1] for p in pts], [p[2] for p in pts], s=40, marker="*", label=f"DRL: {name}",
                   color=f"C{i}", zorder=3)
    ax.set_xlabel("$C_T$")
    ax.set_ylabel("$\\eta$")
    # Drag-producing gaits have meaningless (large negative) eta: keep the thrust side in view.
    etas = [g[1] for g in gaits if g[0] > 0] + [e[2] for e in evals]
    if etas:
        top = max(etas)
        ax.set_ylim(-0.25 * max(top, 0.01), 1.25 * max(top, 0.01))
        hidden = sum(1 for g in gaits if g[1] < -0.25 * max(top, 0.01))
        if hidden:
            ax.text(0.02, 0.02, f"{hidden} drag-producing gaits below the axis", transform=ax.transAxes, fontsize=7)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("thrust against efficiency")
    fig.tight_layout()
    path = os.path.join(out, "pareto.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("--out", help="output directory (default: the study dir)")
    ap.add_argument("--window", type=int, default=10, help="moving-mean window in episodes")
    a = ap.parse_args()
    if not os.path.isdir(a.study):
        sys.exit(f"plot_study.py: {a.study}: no such directory")
    out = a.out or a.study
    os.makedirs(out, exist_ok=True)
    runs = find_runs(a.study)
    written = [p for p in (training_curves(runs, out, a.window), pareto_plot(runs, a.study, out),
                           episodes_to_positive_ct(runs, out, a.window)) if p]
    for p in written:
        print(p)
    if not written:
        sys.exit(f"plot_study.py: nothing to plot under {a.study} (no episodes.csv with PPO episodes, no gaits.csv)")


if __name__ == "__main__":
    main()
