#!/usr/bin/env python3
"""Figures of a fishrl study (matplotlib, Agg): the plotting helper of `deploy/run-study.sh` and the pipeline.

  plot_study.py STUDY_DIR [--out DIR] [--pareto-bc [--bin DIR] [--allow-early-stop]]

STUDY_DIR holds run directories, either directly (one run: STUDY_DIR/episodes.csv) or as
STUDY_DIR/<config>/seed<k>/ (a study). Each run dir has episodes.csv (one row per accepted episode, with the
physics columns ct, cl, cp, eta, st), and may have gaits.csv (gait search) and summary.json (evaluations).

Writes training_curves.png (paper figure "iteration" a: reward, C_T and eta against PPO episodes, mean with a
min-max band over seeds, one line per config) and pareto.png (figure "pareto" a: the trig gaits' (C_T, eta),
their Pareto front, and the DRL policies' deterministic evaluations over it, the best-thrust and best-efficiency
policies ringed).

--pareto-bc adds pareto_bc.png (figure "pareto" b, c): of every run's "PPO final" (summary.json final_eval), the
policy with the highest C_T and the one with the highest eta among C_T > 0, each a column of its link angles and
lateral position over the episode and its midline over the last period. Policies whose deterministic episode
stopped early (e.g. "flow: non-finite") are left out unless --allow-early-stop. The time series are the run's
flow-ppo-final/ CSVs (deploy/figures.sh); where they are missing, or are of another policy than the PPO final,
BIN/fishrl-flow is run into RUN/flow-ppo-final/ as figures.sh does. Missing data: a one-line message, no figure,
exit status 0.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


DPI = 120  # --dpi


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
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def episodes_to_positive_ct(runs, out, window):
    """Per run: the first PPO episode at which the moving mean of C_T over `window` episodes is > 0 (the paper:
    TPPO needs about 200 episodes). An early-stopped episode's C_T counts like any other, so the last column says how
    many of the last 100 PPO episodes stopped early: a thrash that the flow stop ends makes thrust without swimming
    (docs/pipeline.md, "TPPO-20 on the paper's grid"). Writes episodes_to_positive_ct.csv; returns its path."""
    lines = ["config,run,episodes_to_positive_ct,stays_positive_after,early_stopped_of_last_100"]
    for name, dirs in runs.items():
        for d in dirs:
            rows = [r for r in read_csv(os.path.join(d, "episodes.csv")) if r.get("tag") == "ppo"]
            rows.sort(key=lambda r: int(r["episode_id"]))
            ct = smooth([num(r, "ct") for r in rows], window)
            first = next((i + 1 for i, c in enumerate(ct) if i + 1 >= window and c > 0), None)
            # The episode after which the moving mean never again falls to 0 or below (0: positive throughout).
            last_bad = max((i + 1 for i, c in enumerate(ct) if i + 1 >= window and not c > 0), default=0)
            stays = "never" if ct and not ct[-1] > 0 else str(last_bad)
            stopped = sum(1 for r in rows[-100:] if r.get("early_stop"))
            lines.append(f"{name},{os.path.relpath(d, out)},{first if first else 'never'},{stays},{stopped}")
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


def final_evals(runs, root, resolution=None):
    """Every run's "PPO final" (summary.json final_eval, else the result labelled so) with finite C_T and eta; with
    a resolution, its evaluation on that grid instead: the final itself for a run trained there, else its
    refinement check's (runs with neither are left out)."""
    evals = []
    for name, dirs in runs.items():
        for d in dirs:
            p = os.path.join(d, "summary.json")
            if not os.path.exists(p):
                continue
            try:
                with open(p) as f:
                    s = json.load(f)
            except (OSError, ValueError) as e:
                print(f"plot_study.py: {p}: unreadable ({e}); run left out", file=sys.stderr)
                continue
            if resolution is None:
                e = s.get("final_eval") or next((r for r in s.get("results", []) if r.get("label") == "PPO final"), {})
            elif train_resolution(d) == resolution:  # a run trained on that grid: its own final
                e = s.get("final_eval") or {}
            else:
                e = next((r.get("result", {}) for r in s.get("refined", [])
                          if r.get("resolution") == resolution and r.get("result", {}).get("label") == "PPO final"), {})
            ct, eta = num_or(e, "ct"), num_or(e, "eta")
            if not (math.isfinite(ct) and math.isfinite(eta)):
                continue
            rel = os.path.relpath(d, root)
            evals.append({"config": name, "dir": d, "run": rel if rel != "." else name, "ct": ct, "eta": eta,
                          "st": num_or(e, "st"), "early_stop": e.get("early_stop"), "steps": e.get("steps"),
                          "what": str(e.get("what", "")), "return": num_or(e, "return"),
                          "preference": preference(d)})
    return evals


def preference(run_dir):
    """(env.fish.alpha, beta) of RUN/config.pbtxt (the proto's defaults, 1 and 1, where not written), or None."""
    try:
        with open(os.path.join(run_dir, "config.pbtxt")) as f:
            text = f.read()
    except OSError:
        return None
    a, b = re.search(r"\balpha:\s*([-+0-9.eE]+)", text), re.search(r"\bbeta:\s*([-+0-9.eE]+)", text)
    return (float(a.group(1)) if a else 1.0, float(b.group(1)) if b else 1.0)


def train_resolution(run_dir):
    """env.fish.resolution of RUN/config.pbtxt (cells per L*), or None."""
    try:
        with open(os.path.join(run_dir, "config.pbtxt")) as f:
            m = re.search(r"\bresolution:\s*(\d+)", f.read())
    except OSError:
        return None
    return int(m.group(1)) if m else None


def num_or(d, key):
    """A JSON number, else nan (null, missing, a string)."""
    v = d.get(key)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else math.nan


def best_policies(evals, allow_early_stop=False):
    """(best C_T, best eta among C_T > 0, candidates): policies whose episode stopped early are no candidates."""
    cands = [e for e in evals if allow_early_stop or not e["early_stop"]]
    best_ct = max(cands, key=lambda e: e["ct"], default=None)
    best_eta = max((e for e in cands if e["ct"] > 0), key=lambda e: e["eta"], default=None)
    return best_ct, best_eta, cands


def study_gaits(root):
    """The first gaits.csv under the study (every run of a study searches the same gaits), or None."""
    for dirpath, _, files in sorted(os.walk(root)):
        if "gaits.csv" in files:
            return os.path.join(dirpath, "gaits.csv")
    return None


def front_check(evals, gait_rows, resolution, gait_preference=None):
    """One line per policy against the gaits of the same grid: the best gait's return, and the gaits that
    dominate the policy on (C_T, eta). A return compares only under the same (alpha, beta): a run of another
    preference gets no margin (fishrl-gaits --run-dir SEARCH --beta B ranks the search for it)."""
    ok = [r for r in gait_rows if not r.get("early_stop")]
    best = max(ok, key=lambda r: num(r, "return", -math.inf), default=None)
    if best is None:
        return
    grid = f"{resolution} cells" if resolution else "the training grid"
    print(f"against {len(ok)} gaits on {grid}: best gait by return {best.get('index')} "
          f"({num(best, 'return'):.1f}, C_T {num(best, 'ct'):.3f}, eta {num(best, 'eta'):.3f})")
    for e in sorted(evals, key=lambda e: e["run"]):
        stop = f", stopped early: {e['early_stop']}" if e["early_stop"] else ""
        same = gait_preference is None or e.get("preference") in (None, gait_preference)
        margin = (f"{e['return'] - num(best, 'return'):+.1f}" if same else
                  f"alpha {e['preference'][0]:g} beta {e['preference'][1]:g}: not comparable with the gaits' "
                  f"beta {gait_preference[1]:g}")
        head = f"  {e['run']}: return {e['return']:.1f} ({margin}), C_T {e['ct']:.3f}, eta {e['eta']:.3f}"
        if not e["ct"] > 0:  # eta of a drag-producing motion means nothing: no dominance on (C_T, eta)
            print(f"{head}, makes drag{stop}")
            continue
        dom = sorted((r for r in ok if num(r, "ct") >= e["ct"] and num(r, "eta") >= e["eta"]),
                     key=lambda r: -num(r, "eta"))
        print(f"{head}, dominated by {len(dom)} gaits"
              + (f" (the most efficient: {dom[0].get('index')}, C_T {num(dom[0], 'ct'):.3f}, eta {num(dom[0], 'eta'):.3f})"
                 if dom else "") + stop)


def pareto_plot(evals, root, out, allow_early_stop=False, gaits_csv=None, png="pareto.png", title=None):
    gaits_csv = gaits_csv or study_gaits(root)
    gaits = []
    if gaits_csv:
        gaits = [(num(r, "ct"), num(r, "eta")) for r in read_csv(gaits_csv) if not r.get("early_stop")]
    if not gaits and not evals:
        return None
    fig, ax = plt.subplots(figsize=(6.5, 5))
    if gaits:
        ax.scatter([g[0] for g in gaits], [g[1] for g in gaits], s=8, c="0.6", label="trig gaits")
        front = pareto_front(gaits)
        if front:
            ax.plot([p[0] for p in front], [p[1] for p in front], "k-", lw=1.2, label="Pareto front (trig)")
    for i, name in enumerate(sorted({e["config"] for e in evals})):
        pts = [e for e in evals if e["config"] == name]
        ok = [e for e in pts if not e["early_stop"]]
        stopped = [e for e in pts if e["early_stop"]]
        if ok:
            ax.scatter([p["ct"] for p in ok], [p["eta"] for p in ok], s=40, marker="*", label=f"DRL: {name}",
                       color=f"C{i}", zorder=3)
        if stopped:
            ax.scatter([p["ct"] for p in stopped], [p["eta"] for p in stopped], s=40, marker="x", color=f"C{i}",
                       zorder=3, label=f"DRL: {name}, episode stopped early")
    best_ct, best_eta, cands = best_policies(evals, allow_early_stop)
    if len(cands) >= 2:  # one policy is trivially both
        for e, lab, col in ((best_ct, "best $C_T$", "red"), (best_eta, "best $\\eta$", "blue")):
            if e:
                ax.scatter([e["ct"]], [e["eta"]], s=180, facecolors="none", edgecolors=col, linewidths=1.5,
                           zorder=4, label=f"{lab}: {e['run']}")
    ax.set_xlabel("$C_T$")
    ax.set_ylabel("$\\eta$")
    # Drag-producing gaits have meaningless (large negative) eta: keep the thrust side in view.
    etas = [g[1] for g in gaits if g[0] > 0] + [e["eta"] for e in evals]
    if etas:
        top = max(etas)
        ax.set_ylim(-0.25 * max(top, 0.01), 1.25 * max(top, 0.01))
        hidden = sum(1 for g in gaits if g[1] < -0.25 * max(top, 0.01))
        if hidden:
            ax.text(0.02, 0.02, f"{hidden} drag-producing gaits below the axis", transform=ax.transAxes, fontsize=7)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "thrust against efficiency")
    fig.tight_layout()
    path = os.path.join(out, png)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


# ------------------------------------------------------------------------------------------ pareto_bc.png

LINK = 1.0 / 3.0  # link length L in L* (worker/fish/kinematics.h): motion.csv's y is in L
LINK_COLOURS = ["tab:blue", "tab:orange", "tab:green"]  # as tools/flow/plot_flow.py


class Skip(Exception):
    """Missing data for pareto_bc.png: the message says what; the figure is skipped."""


def final_checkpoint(e):
    """The PPO final's checkpoint file: "what" is "PATH (best of K checkpoints, deterministic)"; looked up by
    file name in the run dir first (a moved study), then as written. (Every checkpoint stopped early: "PATH (every
    one of K ...)".)"""
    path = re.split(r" \((?:best of|every one of) ", e["what"])[0].strip()
    if not path:
        return None
    for c in (os.path.join(e["dir"], os.path.basename(path)), path):
        if os.path.isfile(c):
            return os.path.abspath(c)
    return None


def flow_data(e, bindir):
    """RUN/flow-ppo-final/ {motion, midline} rows and the flow JSON of the run's PPO final, made by fishrl-flow
    here when missing or of another policy (its C_T differs from the summary's)."""
    run = os.path.abspath(e["dir"])
    fdir = os.path.join(run, "flow-ppo-final")
    jpath = fdir + ".json"

    def have():
        if not all(os.path.isfile(os.path.join(fdir, f)) for f in ("motion.csv", "midline.csv")):
            return None, "no flow-ppo-final/motion.csv, midline.csv"
        try:
            with open(jpath) as f:
                j = json.load(f)
        except (OSError, ValueError):
            return None, f"no readable {os.path.basename(jpath)}"
        ct = num_or(j, "ct")
        if not (abs(ct - e["ct"]) <= 1e-4 * max(1.0, abs(e["ct"]))):
            return None, f"flow-ppo-final is of another policy ({j.get('policy')}: C_T {ct:.4g}, summary {e['ct']:.4g})"
        return j, ""

    j, why = have()
    if j:
        return j
    ckpt = final_checkpoint(e)
    exe = os.path.join(bindir, "fishrl-flow")
    cfg = os.path.join(run, "config.pbtxt")
    if not ckpt:
        raise Skip(f"{e['run']}: {why}, and its PPO final checkpoint ({e['what']}) is not there to run fishrl-flow on")
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        raise Skip(f"{e['run']}: {why}, and there is no {exe} to make it (--bin DIR)")
    if not os.path.isfile(cfg):
        raise Skip(f"{e['run']}: {why}, and no config.pbtxt to run fishrl-flow with")
    print(f"plot_study.py: {e['run']}: {why}: running fishrl-flow on {os.path.basename(ckpt)}", file=sys.stderr)
    cmd = [exe, "--config", cfg, "--checkpoint", ckpt, "--out-dir", fdir, "--python", sys.executable]
    try:
        with open(jpath, "w") as f:
            r = subprocess.run(cmd, stdout=f, stderr=subprocess.PIPE, text=True, timeout=4 * 3600)
    except (OSError, subprocess.TimeoutExpired) as x:
        raise Skip(f"{e['run']}: fishrl-flow did not run: {x}")
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["(no message)"])[-1]
        raise Skip(f"{e['run']}: fishrl-flow failed (exit {r.returncode}): {last}")
    j, why = have()
    if not j:
        raise Skip(f"{e['run']}: after fishrl-flow: {why}")
    return j


def pareto_bc(evals, root, out, bindir, allow_early_stop=False):
    if not evals:
        raise Skip("no run with a PPO final evaluation (summary.json final_eval with C_T and eta)")
    best_ct, best_eta, cands = best_policies(evals, allow_early_stop)
    left_out = [e for e in evals if e not in cands]
    if not best_ct:
        raise Skip(f"the deterministic episode of every PPO final ({len(evals)}) stopped early (--allow-early-stop)")
    if not best_eta:
        raise Skip("no PPO final with C_T > 0: the best efficiency is undefined")
    cols = [("best thrust", best_ct), ("best efficiency", best_eta)]
    data = [(flow_data(e, bindir), read_csv(os.path.join(e["dir"], "flow-ppo-final", "motion.csv")),
             read_csv(os.path.join(e["dir"], "flow-ppo-final", "midline.csv"))) for _, e in cols]

    fig = plt.figure(figsize=(13, 8.5), layout="constrained")
    outer = fig.add_gridspec(2, 2, height_ratios=[2.4, 1.0])
    axes = [[None, None] for _ in range(3)]
    for c in range(2):
        inner = outer[0, c].subgridspec(2, 1, height_ratios=[1.6, 0.6], hspace=0.04)
        axes[0][c] = fig.add_subplot(inner[0])
        axes[1][c] = fig.add_subplot(inner[1], sharex=axes[0][c])
        axes[2][c] = fig.add_subplot(outer[1, c])
        axes[0][c].tick_params(labelbottom=False)
    for c, ((what, e), (j, mo, mid)) in enumerate(zip(cols, data)):
        t = [num(r, "t") for r in mo]
        win = [num(r, "t") for r in mo if r.get("in_window") == "1"]
        # angles
        ax = axes[0][c]
        for k in range(1, 4):
            ax.plot(t, [num(r, f"theta_{k}") for r in mo], color=LINK_COLOURS[k - 1], label=f"$\\theta_{k}$")
        ax.set_ylabel("link angle (rad)")
        same = " (also best efficiency)" if best_ct is best_eta else ""
        stop = f", stopped: {e['early_stop']}" if e["early_stop"] else ""
        ax.set_title(f"{what}{same}: {e['run']}\n$C_T$ = {e['ct']:.3f},  $\\eta$ = {e['eta']:.3f},  "
                     f"St = {e['st']:.2f}{stop}", fontsize=10)
        # lateral position of joint 0
        ay = axes[1][c]
        ay.plot(t, [num(r, "y") * LINK for r in mo], color="k", lw=1)
        ay.set_ylabel("$y/L^*$ (joint 0)")
        ay.set_xlabel("episode time $tU/L^*$")
        for a in (ax, ay):
            if win:
                a.axvspan(win[0], win[-1], color="grey", alpha=0.15,
                          label="analysis window (last period)" if j.get("window", {}).get("whole_period", True)
                          else "analysis window (whole episode: shorter than one period)")
            a.grid(alpha=0.3)
            a.set_xlim(0, max(t) if t else 1)
        # midline over the last period
        am = axes[2][c]
        steps = {}
        for r in mid:
            steps.setdefault(r["step"], []).append(r)
        for rows in steps.values():
            rows.sort(key=lambda r: int(r["node"]))
            am.plot([num(r, "x_rel") for r in rows], [num(r, "y_rel") for r in rows], color="0.75", lw=0.6, zorder=1)
        nph = 8
        cmap = plt.get_cmap("viridis")
        phase = {s: num(rows[0], "phase") for s, rows in steps.items()}
        for k in range(nph):
            if not phase:
                break
            s = min(phase, key=lambda s: min(abs(phase[s] - k / nph), 1 - abs(phase[s] - k / nph)))
            rows = steps[s]
            am.plot([num(r, "x_rel") for r in rows], [num(r, "y_rel") for r in rows], "-o", ms=2.5, lw=1.3,
                    color=cmap(k / nph), zorder=2, label=f"{k}/{nph}" if k else "t/T = 0")
        am.set_aspect("equal", adjustable="box")
        am.set_xlabel("$(x - x_{joint\\,0})/L^*$   (flow $\\rightarrow$)")
        am.set_ylabel("$(y - y_c)/L^*$")
        period = num_or(j, "period")
        am.set_title(f"midline over the analysis window (T = {period:.3f} $L^*/U$; grey: every step)", fontsize=9)
        am.legend(fontsize=7, ncol=8, loc="upper center", bbox_to_anchor=(0.5, -0.3), columnspacing=0.8,
                  handlelength=1.2, title="phase t/T (origin: episode time 0)", title_fontsize=7)
        am.grid(alpha=0.3)
    for i, row in enumerate(axes[:2]):  # one scale per row: the two policies compare by eye
        lo = min(a.get_ylim()[0] for a in row)
        hi = max(a.get_ylim()[1] for a in row)
        if i == 0:
            hi += 0.3 * (hi - lo)  # room for the legend above the curves
        for a in row:
            a.set_ylim(lo, hi)
    for a in axes[0]:
        a.legend(fontsize=8, loc="upper center", ncol=4)
    ylo = min(a.get_ylim()[0] for a in axes[2])
    yhi = max(a.get_ylim()[1] for a in axes[2])
    ylo, yhi = min(ylo, -0.1), max(yhi, 0.1)
    for a in axes[2]:
        a.set_ylim(ylo, yhi)
    note = f"chosen among {len(cands)} PPO final policies (deterministic evaluations in summary.json); St = f L*/U"
    if left_out:
        note += ";\nleft out, episode stopped early: " + ", ".join(
            f"{e['run']} ({e['early_stop']}; $C_T$ {e['ct']:.2f}, $\\eta$ {e['eta']:.2f})" for e in left_out)
    fig.suptitle(f"DRL policies of {os.path.basename(os.path.abspath(root))}: highest $C_T$ (left), highest "
                 f"$\\eta$ among $C_T > 0$ (right)", fontsize=11)
    fig.supxlabel(note, fontsize=7)
    path = os.path.join(out, "pareto_bc.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study")
    ap.add_argument("--out", help="output directory (default: the study dir)")
    ap.add_argument("--window", type=int, default=10, help="moving-mean window in episodes")
    ap.add_argument("--pareto-bc", action="store_true",
                    help="also pareto_bc.png: link angles and midline of the best-thrust and best-efficiency policy")
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build",
                                                  "bin"),
                    help="directory of fishrl-flow, for runs without flow-ppo-final/ (default: the build's)")
    ap.add_argument("--allow-early-stop", action="store_true",
                    help="let policies whose deterministic episode stopped early be the best ones")
    ap.add_argument("--dpi", type=int, default=120, help="resolution of the PNGs (84 for the small ones in docs/figures)")
    ap.add_argument("--refined", type=int, metavar="R",
                    help="also pareto_R.png: the PPO finals' refinement checks on R cells per L* against --gaits "
                         "(the same search run on R cells), and a table of each final against those gaits")
    ap.add_argument("--gaits", metavar="CSV",
                    help="the gaits.csv of the gait search on the --refined grid (fishrl-learner in GAITS mode)")
    a = ap.parse_args()
    global DPI
    DPI = a.dpi
    if not os.path.isdir(a.study):
        sys.exit(f"plot_study.py: {a.study}: no such directory")
    out = a.out or a.study
    os.makedirs(out, exist_ok=True)
    if a.refined and not (a.gaits and os.path.isfile(a.gaits)):
        sys.exit(f"plot_study.py: --refined {a.refined} needs --gaits, the gaits.csv of the search on that grid "
                 f"(got {a.gaits!r})")
    runs = find_runs(a.study)
    evals = final_evals(runs, a.study)
    written = [p for p in (training_curves(runs, out, a.window), pareto_plot(evals, a.study, out, a.allow_early_stop),
                           episodes_to_positive_ct(runs, out, a.window)) if p]
    if a.refined:
        refined = final_evals(runs, a.study, a.refined)
        front_check(refined, read_csv(a.gaits), a.refined, preference(os.path.dirname(os.path.abspath(a.gaits))))
        p = pareto_plot(refined, a.study, out, a.allow_early_stop, a.gaits, f"pareto_{a.refined}.png",
                        f"thrust against efficiency on {a.refined} cells per L*")
        if p:
            written.append(p)
    if a.pareto_bc:
        try:
            written.append(pareto_bc(evals, a.study, out, a.bin, a.allow_early_stop))
        except Skip as e:
            print(f"plot_study.py: pareto_bc.png skipped: {e}", file=sys.stderr)
        except Exception as e:  # noqa: BLE001  a figure must not fail the study
            print(f"plot_study.py: pareto_bc.png skipped: {type(e).__name__}: {e}", file=sys.stderr)
    for p in written:
        print(p)
    if not written:
        sys.exit(f"plot_study.py: nothing to plot under {a.study} (no episodes.csv with PPO episodes, no gaits.csv)")


if __name__ == "__main__":
    main()
