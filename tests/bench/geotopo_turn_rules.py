#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Scores turn decisions offline from the quality program's --alignment-study lines (issue 15 class 2).

Usage: geotopo_turn_rules.py STUDY_TUNING STUDY_HELDOUT...
where each STUDY file is the output of
  topomorph_geotopo_quality N SEED --no-ablation --alignment-study [flags]
(per pair: both pre-tests' distances, the generator's turn, and for the upright and the turned
alignment, each searched alone in both directions, the direction rule's key and fine P / R). A rule
picks one alignment per pair from these numbers; its fine P / R per category follow without
searching again, so rules are compared exactly as correspond() would score them. Prints per rule
and category the tuning seed's P / R, the held-out mean P / R and how many held-out pairs took the
generator's turn.
"""
import collections
import sys

CATEGORIES = ["chair", "table", "bed", "velocipede", "airplane"]


def load(path):
    rows = []
    for line in open(path):
        if not line.startswith("alignment-study"):
            continue
        f = line.split()
        rows.append(dict(cat=f[1], pu=float(f[2]), pd=float(f[3]), cu=float(f[4]), cd=float(f[5]), truth=int(f[6]),
                         ku=float(f[7]), Pu=float(f[8]), Ru=float(f[9]), kd=float(f[10]), Pd=float(f[11]),
                         Rd=float(f[12]), names=f"{f[13]}>{f[14]}"))
    return rows


def clear(up, down, ambiguity=0.9):  # correspond.cpp clear_alignment
    if down < ambiguity * up - 1e-3:
        return -1
    if up < ambiguity * down - 1e-3:
        return 1
    return 0


def lean(up, down):  # correspond.cpp leaning
    if down < up - 1e-3:
        return -1
    if up < down - 1e-3:
        return 1
    return 0


def by_energy(r, prefer=1, margin=0.0):
    """The energy decides; the other alignment than `prefer` must be below (1 - margin) times its key."""
    if prefer == 1:
        return -1 if r["kd"] < (1 - margin) * r["ku"] - 1e-12 else 1
    return 1 if r["ku"] < (1 - margin) * r["kd"] - 1e-12 else -1


def profile_then_chamfer(r, margin=0.0):  # the default
    v = clear(r["pu"], r["pd"]) or clear(r["cu"], r["cd"])
    return v or by_energy(r, 1, margin)


def consensus(r, margin=0.0):  # TurnTest::Consensus
    pv = clear(r["pu"], r["pd"])
    if pv == 0:
        v = clear(r["cu"], r["cd"])
        if v != 0 and lean(r["pu"], r["pd"]) == -v:
            v = 0
    else:
        v = 0 if lean(r["cu"], r["cd"]) == -pv else pv
    return v or by_energy(r, 1, margin)


def consensus_profile_preferred(r, margin=0.1):
    """Consensus, but where the tests disagree the silhouette's side is kept unless the energy beats it by margin."""
    pv = clear(r["pu"], r["pd"])
    if pv != 0 and lean(r["cu"], r["cd"]) == -pv:
        return by_energy(r, pv, margin)
    return consensus(r)


def consensus_clear_counter(r, counter=0.9):
    """Consensus, but a silhouette verdict is overturned only by a clear chamfer verdict (not a lean)."""
    pv = clear(r["pu"], r["pd"])
    if pv != 0:
        return by_energy(r) if clear(r["cu"], r["cd"], counter) == -pv else pv
    return consensus(r)


RULES = [("profile_then_chamfer", profile_then_chamfer, {}),
         ("+ upright margin 0.1", profile_then_chamfer, {"margin": 0.1}),
         ("consensus", consensus, {}),
         ("consensus + upright margin 0.1", consensus, {"margin": 0.1})]
RULES += [(f"consensus, profile kept by {m}", consensus_profile_preferred, {"margin": m}) for m in (0.1, 0.3, 0.5)]
RULES += [(f"consensus, clear counter {a}", consensus_clear_counter, {"counter": a}) for a in (0.8, 0.9, 0.95)]


def score(rows, rule, kw):
    acc = collections.defaultdict(lambda: [0.0, 0.0, 0, 0])
    for r in rows:
        v = rule(r, **kw)
        p, rec = (r["Pu"], r["Ru"]) if v == 1 else (r["Pd"], r["Rd"])
        a = acc[r["cat"]]
        a[0] += p
        a[1] += rec
        a[2] += 1
        a[3] += (v == -1) == (r["truth"] == 1)
    return {c: (a[0] / a[2], a[1] / a[2], a[3], a[2]) for c, a in acc.items()}


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    tuning, held = load(sys.argv[1]), [load(p) for p in sys.argv[2:]]
    print("rule | per category: tuning P/R, held-out mean P/R, held-out pairs with the generator's turn")
    for name, rule, kw in RULES:
        t = score(tuning, rule, kw)
        h = [score(rows, rule, kw) for rows in held]
        cells = []
        for c in CATEGORIES:
            if c not in t:
                continue
            hp = sum(x[c][0] for x in h) / len(h)
            hr = sum(x[c][1] for x in h) / len(h)
            ok = sum(x[c][2] for x in h)
            n = sum(x[c][3] for x in h)
            cells.append(f"{c[:5]} {t[c][0]:.3f}/{t[c][1]:.3f} {hp:.3f}/{hr:.3f} {ok}/{n}")
        print(f"{name:<32} | " + " | ".join(cells))
    return 0


if __name__ == "__main__":
    sys.exit(main())
