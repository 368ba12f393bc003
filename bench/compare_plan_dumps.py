#!/usr/bin/env python3
"""Compares two bench_plan_dump outputs (files or folders of <config>.txt) field by field.

Usage: bench/compare_plan_dumps.py A B [--ignore-reason]

Fields present in both lines are compared exactly (hex floats); a field only one side has
(e.g. `status`, added with the typed outcomes) is reported once per file, not as a difference,
but its consistency is checked: status=ok exactly when feasible=1. Exit 0 when nothing differs,
1 otherwise; the first differences are printed with their target index.
"""
import os
import sys


def parse(path):
    rows = []
    with open(path) as f:
        for line in f:
            fields = {}
            for part in line.rstrip("\n").split("\t"):
                k, _, v = part.partition("=")
                fields[k] = v
            rows.append(fields)
    return rows


def compare(a, b, ignore_reason):
    ra, rb = parse(a), parse(b)
    diffs, notes = [], set()
    if len(ra) != len(rb):
        diffs.append(f"{len(ra)} lines against {len(rb)}")
    for x, y in zip(ra, rb):
        for side in (x, y):
            if "status" in side and (side["status"] == "ok") != (side.get("feasible") == "1"):
                diffs.append(f"i={side.get('i')}: status {side['status']} with feasible={side.get('feasible')}")
        for k in sorted(set(x) | set(y)):
            if k not in x or k not in y:
                notes.add(f"field '{k}' only in {'B' if k in y else 'A'}")
                continue
            if k == "reason" and ignore_reason:
                continue
            if x[k] != y[k]:
                diffs.append(f"i={x.get('i')}: {k}: {x[k][:160]!r} != {y[k][:160]!r}")
    return diffs, notes


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    ignore_reason = "--ignore-reason" in sys.argv
    if len(args) != 2:
        print(__doc__)
        return 2
    a, b = args
    pairs = []
    if os.path.isdir(a):
        for name in sorted(os.listdir(a)):
            if name.endswith(".txt"):
                pairs.append((os.path.join(a, name), os.path.join(b, name)))
    else:
        pairs.append((a, b))
    bad = 0
    for pa, pb in pairs:
        if not os.path.exists(pb):
            print(f"{os.path.basename(pa)}: missing in B")
            bad += 1
            continue
        diffs, notes = compare(pa, pb, ignore_reason)
        n = len(parse(pa))
        print(f"{os.path.basename(pa)}: {n} targets, {len(diffs)} differences"
              + (f" ({'; '.join(sorted(notes))})" if notes else ""))
        for d in diffs[:10]:
            print("  " + d)
        bad += bool(diffs)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
