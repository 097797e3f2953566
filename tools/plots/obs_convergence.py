#!/usr/bin/env python3
"""How far a policy's observations move with the grid: the same episode's per-step CSVs on several grids.

  obs_convergence.py [--skip N] [--kinematic K] COARSE.csv ... FINE.csv

Each CSV is `fishrl-episode --csv` of one episode (the same config and the same gait or action file; a trig gait
makes the kinematic observations identical on every grid, so only the flow's part can differ). The last file is
the reference. For every other file, against the reference and against the next finer file, it prints the
relative rms difference of each observation after the first N steps (default 50, the start-up), over the
reference's rms of that observation: the first K observations (default 7: theta, omega, y) and the rest (the
pressures) as two groups, each group's figure the rms over its members, and the per-observation figures.

A policy trained on the coarse grid meets, on the fine one, inputs this far from the ones it learnt on: the
13 pressures at 48 cells per L* differ from 192 cells by about a third for the study's strong gait, where its
C_T moves by a tenth (docs/pipeline.md, "Pressure observations on the training grid").
"""
import argparse
import csv
import math
import sys


def read_obs(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"obs_convergence.py: {path} has no steps")
    names = [k for k in rows[0] if k.startswith("obs_")]
    if not names:
        sys.exit(f"obs_convergence.py: {path} has no obs_ columns (is it fishrl-episode --csv?)")
    try:
        return names, [[float(r[k]) for k in names] for r in rows]
    except (TypeError, ValueError) as e:
        sys.exit(f"obs_convergence.py: {path}: a row is short or not a number ({e}); was the episode cut?")


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values)) if values else 0.0


def compare(a, b, skip):
    """Per observation: rms(a - b) / rms(b) over the steps after `skip`, and each one's rms(b)."""
    steps = range(skip, min(len(a), len(b)))
    out = []
    for k in range(len(b[0])):
        ref = rms([b[t][k] for t in steps])
        diff = rms([a[t][k] - b[t][k] for t in steps])
        out.append((diff, ref))
    return out


def group(parts):
    ref = math.sqrt(sum(r * r for _, r in parts))
    diff = math.sqrt(sum(d * d for d, _ in parts))
    return diff / ref if ref > 0 else (0.0 if diff == 0 else math.inf)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csvs", nargs="+", help="coarse to fine; the last is the reference")
    ap.add_argument("--skip", type=int, default=50, help="steps left out at the start (default 50)")
    ap.add_argument("--kinematic", type=int, default=7, help="the first K observations are kinematic (default 7)")
    args = ap.parse_args()
    if len(args.csvs) < 2:
        sys.exit("obs_convergence.py: give at least two CSVs (coarse ... fine)")
    data = [read_obs(p) for p in args.csvs]
    names = data[-1][0]
    for p, (n, rows) in zip(args.csvs, data):
        if n != names:
            sys.exit(f"obs_convergence.py: {p} has other observations than {args.csvs[-1]}")
        if len(rows) <= args.skip:
            sys.exit(f"obs_convergence.py: {p} has {len(rows)} steps, not more than --skip {args.skip}")
    K = min(args.kinematic, len(names))
    pairs = [(i, len(data) - 1) for i in range(len(data) - 1)]
    pairs += [(i, i + 1) for i in range(len(data) - 2)]
    print(f"relative rms difference after step {args.skip} (rms of the difference over the rms of the second file)")
    print(f"{'file':<28} {'against':<28} {'kinematic':>10} {'the rest':>10}  per observation of the rest")
    for i, j in pairs:
        parts = compare(data[i][1], data[j][1], args.skip)
        kin = group(parts[:K])
        rest = group(parts[K:]) if len(parts) > K else float("nan")
        each = " ".join(f"{d / r:.2f}" if r > 0 else "-" for d, r in parts[K:])
        print(f"{args.csvs[i][-28:]:<28} {args.csvs[j][-28:]:<28} {kin:10.3f} {rest:10.3f}  {each}")


if __name__ == "__main__":
    main()
