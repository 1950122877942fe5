#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""GeoTopo fine precision / recall per category over several generator seeds (issue 15: tune on one
seed, judge on others), from the quality program's tables.

Usage: geotopo_quality_sweep.py QUALITY_BINARY [--count N] [--seeds 2026,7,11,23] [--exact]
                                [--label NAME] [-- extra quality-program flags]
Runs `QUALITY_BINARY N SEED --no-ablation [--exact] [flags]` per seed (one at a time, niced) and
prints per category the baseline and GeoTopo fine P / R of every seed, then the mean and the spread
(max − min) over the held-out seeds (every seed but the first, the tuning seed).
"""
import argparse
import os
import re
import subprocess
import sys

ROW = re.compile(r"^(\w+)\s+(\d+) \| ([\d.]+) ([\d.]+) \([^)]*\) \| [\d.]+ [\d.]+ \([^)]*\) \| ([\d.]+) ([\d.]+) \(")
SPEED = re.compile(r"p50 ([\d.]+) ms")


def run(binary, count, seed, exact, extra):
    cmd = ["nice", binary, str(count), str(seed), "--no-ablation"] + (["--exact"] if exact else []) + extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    rows, p50 = {}, None
    for line in out.splitlines():
        m = ROW.match(line)
        if m:
            rows[m.group(1)] = tuple(float(m.group(k)) for k in (3, 4, 5, 6))
        s = SPEED.search(line)
        if s:
            p50 = float(s.group(1))
    return rows, p50


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--count", type=int, default=8)
    ap.add_argument("--seeds", default="2026,7,11,23")
    ap.add_argument("--exact", action="store_true")
    ap.add_argument("--label", default="GeoTopo")
    args, extra = ap.parse_known_args()
    extra = [x for x in extra if x != "--"]
    seeds = [int(s) for s in args.seeds.split(",")]
    results = {s: run(os.path.abspath(args.binary), args.count, s, args.exact, extra) for s in seeds}
    cats = list(results[seeds[0]][0].keys())
    print(f"fine P / R, {args.count} shapes per category{', exact' if args.exact else ''}; "
          f"tuning seed {seeds[0]}, held-out {','.join(map(str, seeds[1:]))}; {args.label} {' '.join(extra)}")
    head = " | ".join(f"seed {s:>4} base P R   geo P R  " for s in seeds)
    print(f"{'category':<11} | {head} | held-out mean geo P R (spread P R)")
    for c in cats:
        cells = []
        for s in seeds:
            b_p, b_r, g_p, g_r = results[s][0][c]
            cells.append(f"{b_p:.3f} {b_r:.3f} {g_p:.3f} {g_r:.3f}")
        held = [results[s][0][c] for s in seeds[1:]]
        if held:
            gp = [h[2] for h in held]
            gr = [h[3] for h in held]
            summary = f"{sum(gp) / len(gp):.3f} {sum(gr) / len(gr):.3f} ({max(gp) - min(gp):.3f} {max(gr) - min(gr):.3f})"
        else:
            summary = "-"
        print(f"{c:<11} | " + " | ".join(f"{x:<27}" for x in cells) + f" | {summary}")
    print("p50 ms per pair: " + ", ".join(f"seed {s}: {results[s][1]}" for s in seeds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
