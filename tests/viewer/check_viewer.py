#!/usr/bin/env python3
"""The viewer in a real browser (ctest label `viewer`).

Plans and simulates a throw of configs/panda_ball_robust.yaml, writes `throwkit view` pages of the
plan and of the simulated run, opens each in headless Chromium with software WebGL (SwiftShader)
at two times of the throw (?t=...: before the release and in flight), and checks:
  * no JavaScript error (the page writes every error into #tk-report and the title; the report
    must be there, i.e. the page script ran to the end);
  * the report lists the robot, the box and the object on screen;
  * the screenshot has pixels of the robot's, the box's and (in flight) the object's colours in
    the screen boxes the page reports for them (shading keeps the hue; the background and floor
    are grey).
Usage: check_viewer.py THROWKIT_BINARY SOURCE_DIR WORK_DIR
A copy of the plan page with an injected script error must be reported as failing (the detector
is checked too). Screenshots stay in WORK_DIR (plan_t1.png, sim_t2.png, ...).
"""
import colorsys
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import time

from PIL import Image

W, H = 1000, 700    # browser window
CW, CH = 1000, 600  # canvas (?w=&h=), so the page's screen boxes and the screenshot agree


def run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)
    if r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def browser(exe, url, extra, profile, size=(W, H)):
    # its own profile per run: parallel runs on one profile wait on each other's lock
    cmd = [exe, "--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
           f"--user-data-dir={profile}",
           "--in-process-gpu", "--hide-scrollbars", "--no-first-run", "--disable-extensions",
           f"--window-size={size[0]},{size[1]}", "--force-device-scale-factor=1", *extra, url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)


def hue_pixels(img, box, rgb, min_sat=0.35):
    """Pixels in box (x0, y0, x1, y1, widened by 3 px) whose hue is within 14 degrees of rgb's."""
    h0 = colorsys.rgb_to_hsv(*[c / 255 for c in rgb])[0]
    x0, y0, x1, y1 = box
    x0, y0 = max(0, x0 - 3), max(0, y0 - 3)
    x1, y1 = min(img.width - 1, x1 + 3), min(img.height - 1, y1 + 3)
    if x1 < x0 or y1 < y0:
        return 0
    n = 0
    px = img.load()
    for y in range(y0, y1 + 1):
        for x in range(x0, x1 + 1):
            r, g, b = px[x, y][:3]
            h, s, v = colorsys.rgb_to_hsv(r / 255, g / 255, b / 255)
            d = min(abs(h - h0), 1 - abs(h - h0)) * 360
            if s >= min_sat and v >= 0.15 and d <= 14:
                n += 1
    return n


def rgb(hexcol):
    return tuple(int(hexcol[i:i + 2], 16) for i in (1, 3, 5))


def main():
    exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
    chrome = chromium()
    if not chrome:
        print("SKIP: no chromium on PATH (scripts/install-deps.sh installs it)")
        return 77
    os.makedirs(work, exist_ok=True)
    cfg = os.path.join(src, "configs", "panda_ball_robust.yaml")
    plan, sim = os.path.join(work, "plan.json"), os.path.join(work, "sim.json")
    run([exe, "plan", "--config", cfg, "--out", plan])
    r = run([exe, "simulate", "--config", cfg, "--nominal", "--record", sim])
    print(r.stdout.strip())
    try:  # the record against its schema (Debian's python3-jsonschema)
        import jsonschema
        jsonschema.validate(json.load(open(sim)), json.load(open(os.path.join(src, "schema", "sim_record.schema.json"))))
    except ImportError:
        print("note: python3-jsonschema missing, the record's schema is not checked")
    pages = {"plan": os.path.join(work, "plan.html"), "sim": os.path.join(work, "sim.html")}
    run([exe, "view", plan, "--config", cfg, "--out", pages["plan"]])
    run([exe, "view", plan, "--sim", sim, "--out", pages["sim"]])  # config from the record
    p = json.load(open(plan))
    t_rel = p["release"]["time"]
    times = {"t1": round(0.6 * t_rel, 3), "t2": round(t_rel + 0.5 * p["flight"]["flight_time"], 3)}
    for name, f in pages.items():
        print(f"{name}.html: {os.path.getsize(f)} bytes")

    # One browser run per page, both times in it: a harness page with one iframe per time, each
    # copying its #tk-report into the harness DOM (file:// pages may read each other with
    # --allow-file-access-from-files); the screenshot is cut into the views. The two pages run
    # in parallel.
    views = [(name, tk, t) for name in pages for tk, t in times.items()]

    # The detector itself: a copy of the plan page with a script error must be reported as one.
    broken = os.path.join(work, "broken.html")
    text = open(pages["plan"]).read()
    marker = "'use strict';"
    if marker not in text:
        sys.exit("FAIL: the page script lacks 'use strict'; (the broken-page check cannot inject its error)")
    open(broken, "w").write(text.replace(marker, marker + " tkNoSuchFunction();", 1))

    def harness_run(name):
        srcs = [f"file://{os.path.abspath(pages[name])}?t={t}&w={CW}&h={CH}" for t in times.values()]
        if name == "plan":
            srcs.append(f"file://{broken}?t=0&w={CW}&h={CH}")
        frames = "".join(
            f'<iframe id="f{k}" src="{src}" '
            f'style="position:absolute;left:0;top:{k * H}px;width:{W}px;height:{H}px;border:0"></iframe>'
            for k, src in enumerate(srcs))
        harness = os.path.join(work, f"harness_{name}.html")
        with open(harness, "w") as f:
            f.write('<!DOCTYPE html><html><body style="margin:0">' + frames + '<script>\n'
                    'window.addEventListener("load", function () {\n'
                    f'  for (let k = 0; k < {len(srcs)}; ++k) {{\n'
                    '    const p = document.createElement("pre"); p.id = "report" + k;\n'
                    '    try { const r = document.getElementById("f" + k).contentDocument.getElementById("tk-report");\n'
                    '          p.textContent = r ? r.textContent : ""; } catch (e) { p.textContent = "HARNESS: " + e; }\n'
                    '    document.body.appendChild(p); }\n'
                    '});\n</script></body></html>')
        shot = os.path.join(work, f"harness_{name}.png")
        if os.path.exists(shot):
            os.remove(shot)
        profile = os.path.join(work, f"profile_{name}")
        shutil.rmtree(profile, ignore_errors=True)
        t0 = time.time()
        dom = browser(chrome, "file://" + harness, ["--allow-file-access-from-files", "--dump-dom",
                                                    f"--screenshot={shot}"], profile, (W, len(srcs) * H))
        return dom, shot, time.time() - t0

    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        runs = dict(zip(pages, pool.map(harness_run, pages)))
    for name, (dom, shot, secs) in runs.items():
        print(f"browser run for {name}.html: {secs:.1f} s")
        if not os.path.exists(shot):
            sys.exit(f"FAIL: no screenshot of {name}.html\n{dom.stderr[-2000:]}")
    failures = []
    m = re.search(rf'<pre id="report{len(times)}">(.*?)</pre>', runs["plan"][0].stdout, re.S)
    if not m or "tkNoSuchFunction" not in m.group(1) or '"ok":false' not in m.group(1).replace("&quot;", '"'):
        failures.append("broken.html: the injected script error was not reported (the error detector is blind): "
                        + (m.group(1)[:300] if m else "no report"))
    for name, tk, t in views:
        dom, shot, _ = runs[name]
        k = list(times).index(tk)
        if True:
            where = f"{name}.html?t={t}"
            m = re.search(rf'<pre id="report{k}">(.*?)</pre>', dom.stdout, re.S)
            text = m.group(1).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&") if m else ""
            if not text.strip() or text.startswith("HARNESS"):
                failures.append(f"{where}: no #tk-report (the page script did not finish) {text[:200]}; "
                                f"stderr:\n{dom.stderr[-1500:]}")
                continue
            rep = json.loads(text)
            if not rep.get("ok") or rep.get("errors"):
                failures.append(f"{where}: JavaScript errors: {rep.get('errors')}")
            if abs(rep["t"] - t) > 1e-6:
                failures.append(f"{where}: the page shows t = {rep['t']}, not the ?t= asked for")
            png = os.path.join(work, f"{name}_{tk}.png")
            Image.open(shot).convert("RGB").crop((0, k * H, W, (k + 1) * H)).save(png)
            img = Image.open(png).convert("RGB")
            checks = [("robot", "robot"), ("box", "box")]
            if tk == "t2":
                checks.append(("object", "object"))
                if name == "sim":
                    checks.append(("simObject", "simObject"))
            counts = {}
            for item, colour in checks:
                box = rep["items"].get(item)
                if not box:
                    failures.append(f"{where}: the report has no screen box for {item}")
                    continue
                n = hue_pixels(img, box, rgb(rep["colors"][colour]))
                counts[item] = n
                if n < 15:
                    failures.append(f"{where}: only {n} pixels of the {item} colour {rep['colors'][colour]} in its "
                                    f"screen box {box} (screenshot {png})")
            print(f"{where}: {rep['webgl']}, {rep['renderer']}, colour pixels {counts}")
    if failures:
        print("FAIL:\n" + "\n".join(failures))
        return 1
    print("PASS: 2 pages x 2 times, no JavaScript errors, robot, box and object drawn")
    return 0


if __name__ == "__main__":
    sys.exit(main())
