#!/usr/bin/env python3
"""Every checkpoint of a run evaluated at two grids (fishrl-episode JSON, one file per checkpoint and grid:
<ckpt>-<cells>.json): a table, each grid's ranking, and whether the training grid's pick is also the finer grid's.
   ckpt_table.py DIR COARSE FINE [GAIT_COARSE GAIT_FINE]   (the best gait's returns, to print the margins)"""
import glob
import json
import os
import sys


def load(path):
    with open(path) as f:
        return json.loads(f.read().strip().splitlines()[-1])


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: -values[i])
    r = [0] * len(values)
    for k, i in enumerate(order):
        r[i] = k + 1
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    n = len(a)
    return 1 - 6 * sum((x - y) ** 2 for x, y in zip(ra, rb)) / (n * (n * n - 1))


def main():
    d, coarse, fine = sys.argv[1], sys.argv[2], sys.argv[3]
    gait = (float(sys.argv[4]), float(sys.argv[5])) if len(sys.argv) > 5 else None
    rows = []
    for f in sorted(glob.glob(os.path.join(d, f"*-{coarse}.json"))):
        name = os.path.basename(f)[: -len(f"-{coarse}.json")]
        g = os.path.join(d, f"{name}-{fine}.json")
        if not os.path.exists(g):
            continue
        rows.append((name, load(f), load(g)))
    if not rows:
        sys.exit(f"ckpt_table.py: no checkpoint in {d} has both {coarse} and {fine}")
    # An episode that stopped early is ranked by its return like the others (the pipeline's pick takes only
    # those that ran to the time limit: marked here).
    full = [r for r in rows if r[1]["early_stop"] is None]
    rc = ranks([r[1]["return"] for r in rows])
    rf = ranks([r[2]["return"] for r in rows])
    print(f"| checkpoint | {coarse}: return / C_T / eta | {fine}: return / C_T / eta | rank at {coarse} | rank at {fine} |")
    print("|---|---|---|---:|---:|")
    for k, (name, a, b) in enumerate(rows):
        stop = lambda e: "" if e["early_stop"] is None else f" (stop: {e['early_stop']}, {e['steps']} steps)"
        print(f"| {name} | {a['return']:.0f} / {a['ct']:.3f} / {a['eta']:.3f}{stop(a)} | "
              f"{b['return']:.0f} / {b['ct']:.3f} / {b['eta']:.3f}{stop(b)} | {rc[k]} | {rf[k]} |")
    if not full:
        sys.exit(f"ckpt_table.py: no checkpoint in {d} ran to the time limit at {coarse} cells: no pick to compare")
    pick = max(full, key=lambda r: r[1]["return"])
    best_fine = max(rows, key=lambda r: r[2]["return"])
    print()
    print(f"Spearman rank correlation of the returns, {coarse} against {fine}: "
          f"{spearman([r[1]['return'] for r in rows], [r[2]['return'] for r in rows]):.3f} over {len(rows)} checkpoints")
    print(f"the {coarse}-cell pick (best return of those that ran to the limit): {pick[0]}: "
          f"{pick[1]['return']:.0f} at {coarse}, {pick[2]['return']:.0f} at {fine}")
    print(f"the best at {fine}: {best_fine[0]}: {best_fine[1]['return']:.0f} at {coarse}, {best_fine[2]['return']:.0f} at {fine}")
    if gait:
        print(f"against the best gait ({gait[0]:.0f} / {gait[1]:.0f}): the pick {pick[1]['return'] - gait[0]:+.0f} / "
              f"{pick[2]['return'] - gait[1]:+.0f}; the {fine}-cell best {best_fine[1]['return'] - gait[0]:+.0f} / "
              f"{best_fine[2]['return'] - gait[1]:+.0f}")
        above = [r[0] for r in rows if r[2]["return"] > gait[1]]
        print(f"checkpoints above the gait at {fine}: {len(above)} of {len(rows)}" + (f" ({', '.join(above)})" if above else ""))


if __name__ == "__main__":
    main()
