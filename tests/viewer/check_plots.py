#!/usr/bin/env python3
"""The SVG plots people read (ctest plot_svg, label `viewer`).

`throwkit plan --plot` on panda_ball_robust and `throwkit bench table1` (4 throws) and
`bench perturbations`-style figures are parsed as XML and checked for what makes them readable:
  * the plan plot has the side and the top view, joint panels with limit lines, the tool-speed
    cap, and legends;
  * every axis' tick labels are at nice values: equally spaced with a step of 1, 2, 2.5 or 5 x 10^k;
  * axis labels do not sit on the tick labels (the y label left of the widest tick label, the x
    label below the ticks);
  * nothing is drawn outside the canvas (every text's anchor inside it, with its estimated width).
Usage: check_plots.py THROWKIT_BINARY SOURCE_DIR WORK_DIR
"""
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

NS = "{http://www.w3.org/2000/svg}"


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=200)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def nice(step):
    m = step / 10 ** math.floor(math.log10(step))
    return any(abs(m - n) < 1e-6 for n in (1, 2, 2.5, 5, 10))


def check_svg(path, failures, need_titles=(), need_legend=()):
    root = ET.parse(path).getroot()
    W, H = float(root.get("width")), float(root.get("height"))
    texts = [(t, "".join(t.itertext())) for t in root.iter(NS + "text")]
    # nothing outside the canvas
    for t, s in texts:
        x, y = float(t.get("x")), float(t.get("y"))
        size = float(t.get("font-size", 12))
        width = 0.6 * size * len(s)
        anchor = t.get("text-anchor", "start")
        left = x - (width if anchor == "end" else width / 2 if anchor == "middle" else 0)
        if t.get("transform"):  # rotated y label: its extent runs vertically
            left, width = x - size, size
            if y - 0.3 * size * len(s) < 0 or y + 0.3 * size * len(s) > H:
                failures.append(f"{path}: rotated label '{s}' runs off the canvas")
        if left < 0 or left + width > W + 1 or y < size * 0.7 or y > H:
            failures.append(f"{path}: text '{s}' at ({x:.0f}, {y:.0f}) is (partly) outside the {W:.0f} x {H:.0f} canvas")
    # boxes (frames, legends, bars) inside the canvas
    for r in root.iter(NS + "rect"):
        if r.get("width", "").endswith("%"):
            continue
        x, y, w, h = (float(r.get(k, 0)) for k in ("x", "y", "width", "height"))
        if x < -0.5 or y < -0.5 or x + w > W + 0.5 or y + h > H + 0.5:
            failures.append(f"{path}: a rect at ({x:.0f}, {y:.0f}) size {w:.0f} x {h:.0f} leaves the canvas")
    # per panel: ticks at nice values, labels apart from the ticks
    panels = [g for g in root.iter(NS + "g") if g.get("class") == "axes"]
    if not panels:
        failures.append(f"{path}: no axes panels")
    titles = []
    for g in panels:
        title = g.get("data-title")
        titles.append(title)
        for cls in ("xtick", "ytick"):
            vals = [float("".join(t.itertext())) for t in g.iter(NS + "text") if t.get("class") == cls]
            if len(vals) < 2:
                failures.append(f"{path}: panel '{title}' has {len(vals)} {cls} labels")
                continue
            steps = [b - a for a, b in zip(vals, vals[1:])]
            if cls == "ytick":
                steps = [abs(s) for s in steps]
            if any(abs(s - steps[0]) > 1e-6 * max(1, abs(steps[0])) for s in steps) or not nice(steps[0]):
                failures.append(f"{path}: panel '{title}' {cls} labels {vals} are not evenly spaced at a nice step")
        yl = [t for t in g.iter(NS + "text") if t.get("class") == "ylabel"]
        yt = [t for t in g.iter(NS + "text") if t.get("class") == "ytick"]
        if yl and yt:
            lab_x = float(yl[0].get("x"))
            widest = max(0.6 * 10 * len("".join(t.itertext())) for t in yt)
            tick_x = float(yt[0].get("x"))
            if lab_x + 6 > tick_x - widest:
                failures.append(f"{path}: panel '{title}' y label overlaps its tick labels")
        xl = [t for t in g.iter(NS + "text") if t.get("class") == "xlabel"]
        xt = [t for t in g.iter(NS + "text") if t.get("class") == "xtick"]
        if xl and xt and float(xl[0].get("y")) - 12 < float(xt[0].get("y")):
            failures.append(f"{path}: panel '{title}' x label overlaps its tick labels")
    for need in need_titles:
        if not any(need in (t or "") for t in titles):
            failures.append(f"{path}: no panel titled '{need}' (panels: {titles})")
    legend = [s for t, s in texts if t.get("class") == "legend-entry"]
    for need in need_legend:
        if not any(need in s for s in legend):
            failures.append(f"{path}: no legend entry '{need}' (legend: {legend})")
    return root


def main():
    exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    failures = []
    cfg = os.path.join(src, "configs", "panda_ball_robust.yaml")
    plot = os.path.join(work, "plan.svg")
    run([exe, "plan", "--config", cfg, "--plot", plot])
    root = check_svg(plot, failures,
                     need_titles=("side view", "top view", "joint positions", "joint velocities",
                                  "joint accelerations", "tool speed"),
                     need_legend=("limit", "cap 1.70 m/s", "predicted flight", "target box", "box opening",
                                  "release", "panda_joint1"))
    # the limit lines are drawn at +-1 of the normalised joint panels: dashed red lines
    dashed = [p for p in root.iter(NS + "polyline") if p.get("stroke") == "#d62728" and p.get("stroke-dasharray")]
    if len(dashed) < 7:  # 2 per joint panel + the speed cap
        failures.append(f"{plot}: {len(dashed)} limit lines, expected at least 7")
    out = os.path.join(work, "table1")
    run([exe, "bench", "table1", "--configs", os.path.join(src, "configs", "panda_ball.yaml"), "--throws", "4",
         "--out", out, "--json"])
    check_svg(os.path.join(out, "panda_ball_scatter.svg"), failures, need_legend=("in the box", "box opening"))
    check_svg(os.path.join(out, "panda_ball_map.svg"), failures, need_legend=("in the box",))
    if failures:
        print("FAIL:\n" + "\n".join(failures))
        return 1
    print("PASS: plan plot and table1 figures readable (views, limits, legends, nice ticks, nothing off the canvas)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
