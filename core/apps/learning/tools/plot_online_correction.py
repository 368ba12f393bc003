#!/usr/bin/python3
"""Plots the CSV of throwkit-online-correction: landing error per throw with and without the
online correction (SYNTHETIC). Usage: plot_online_correction.py IN.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
n = [int(r["throw"]) for r in rows]
plain = [1000 * float(r["error_plain_m"]) for r in rows]
corr = [1000 * float(r["error_corrected_m"]) for r in rows]
fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(n, plain, "o-", label="no correction (planner: C_d 0.47, delay 30 ms short)")
ax.plot(n, corr, "s-", label="online residual correction")
ax.set_xlabel("throw")
ax.set_ylabel("landing error (mm)")
ax.set_title("SYNTHETIC: ball flown in MuJoCo (C_d 0.611)")
ax.set_xticks(n)
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
