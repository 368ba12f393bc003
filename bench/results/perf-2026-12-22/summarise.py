#!/usr/bin/env python3
"""Prints the before/after figures of the `throwkit bench plan` JSON files in this folder:
summarise.py PREFIX (e.g. robust, box): PREFIX_before_seedN.json and PREFIX_after_seedN.json."""
import json, sys, glob, os
here = os.path.dirname(os.path.abspath(__file__))
pre = sys.argv[1]
keys = ['median_ms', 'p99_ms', 'cpu_median_ms', 'cpu_p99_ms', 'exhaustive_cpu_median_ms', 'feasible_share',
        'same_best_as_exhaustive', 'replan_hz']
print('| seed | run | ' + ' | '.join(keys) + ' | stage medians (wall ms) |')
print('|' + '---|' * (len(keys) + 3))
for s in (1, 2, 3):
    row = {}
    for run in ('before', 'after'):
        f = os.path.join(here, f'{pre}_{run}_seed{s}.json')
        if not os.path.exists(f): continue
        j = json.load(open(f))
        row[run] = j
        st = ', '.join(f"{k} {v['median_ms']}" for k, v in sorted(j['stage_ms'].items()))
        print(f'| {s} | {run} | ' + ' | '.join(str(j.get(k)) for k in keys) + f' | {st} |')
    if len(row) == 2:
        r = lambda k: row['before'][k] / row['after'][k]
        print(f'| {s} | ratio before/after | {r("median_ms"):.2f} | {r("p99_ms"):.2f} | {r("cpu_median_ms"):.2f} | {r("cpu_p99_ms"):.2f} | | | | | |')
