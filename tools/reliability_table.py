#!/usr/bin/python3
"""Reruns the bad-input classes of docs/reliability.md against the built CLI and regenerates the
table between the markers in docs/reliability.md (issue 24, deliverable 5).

    /usr/bin/python3 tools/reliability_table.py --cli build/bin/throwkit [--quick] [--write]
        [--cache-seed build/test_cache] [--work DIR] [--timeout 60]

Every case runs `throwkit` with one bad input (or a good control) and is classified:
  expected      the outcome the class promises: exit 1 with a message naming the input (error),
                exit 2 with the reason (infeasible), exit 0 with a warning (rebuilt cache), or
                exit 0 (good control)
  unclear       the right exit code, but the message lacks what it must name
  crash         killed by a signal, or an uncaught exception / sanitizer report on stderr
  hang          no exit within --timeout seconds (the process is killed)
  wrong success exit 0 where an error or infeasible answer is due
  other         any other exit code
--quick runs a subset (one or two cases per class; what the ctest `reliability_table` runs).
Exit status: 1 when any case crashed, hung or succeeded wrongly (also with --write), else 0.
Inputs come from the fuzz corpus (tests/fuzz/corpus/*/bad-*), from cases generated here (deep
nesting, FIFOs, /dev/zero, duplicated plugins, corrupted cache files) and from the CLI argument
cases of tests/unit/test_cli_args.cpp.
"""
import argparse
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import time

BEGIN = "<!-- reliability-table:begin (tools/reliability_table.py --write regenerates this table) -->"
END = "<!-- reliability-table:end -->"


class Case:
    def __init__(self, cls, name, args, expect, needle="", env=None, setup=None):
        self.cls, self.name, self.args, self.expect = cls, name, args, expect
        self.needle, self.env, self.setup = needle, env or {}, setup


def classify(case, rc, out, err, hung):
    if hung:
        return "hang"
    text = out + err
    if rc < 0 or rc in (134, 136, 139) or re.search(
            r"terminate called|Segmentation fault|AddressSanitizer|UndefinedBehaviorSanitizer|"
            r"ThreadSanitizer|runtime error:|std::bad_alloc|core dumped", text):
        return "crash"
    want = {"error": 1, "infeasible": 2, "warning": 0, "ok": 0}[case.expect]
    if rc == 0 and want != 0:
        return "wrong success"
    if rc != want:
        return "other"
    if case.expect == "warning" and "warning" not in err:
        return "unclear"
    if case.expect in ("error", "infeasible") and not err.strip() and not out.strip():
        return "unclear"
    needles = case.needle if isinstance(case.needle, tuple) else (case.needle,)
    if case.needle and not any(n in text for n in needles):
        return "unclear"
    return "expected"


def run(cli, case, timeout, base_env):
    if case.setup:
        case.setup()
    env = dict(base_env)
    env.update(case.env)
    t0 = time.time()
    p = subprocess.Popen([cli] + case.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, env=env, start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
        hung = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        hung = True
    dt = time.time() - t0
    out, err = out.decode(errors="replace"), err.decode(errors="replace")
    return classify(case, p.returncode, out, err, hung), p.returncode, dt, (err or out).strip()


def build_cases(src, work, cli, quick):
    os.makedirs(work, exist_ok=True)
    ball_cfg = os.path.join(src, "configs/panda_ball.yaml")
    ball = open(os.path.join(src, "tests/fuzz/corpus/config/good-panda-ball.yaml")).read().replace("@SRC@", src)
    urdf = os.path.join(src, "robots/panda/panda.urdf")
    limits = os.path.join(src, "robots/panda/panda.limits.yaml")
    obj = os.path.join(src, "objects/ball.yaml")
    cases = []

    def write(name, text):
        p = os.path.join(work, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def config_with(name, frm, to):
        assert frm in ball, frm
        return write(name, ball.replace(frm, to))

    def corpus(kind):
        files = sorted(glob.glob(os.path.join(src, "tests/fuzz/corpus", kind, "bad-*")))
        return files[:2] if quick else files

    # configs (the fuzz corpus's bad configs, paths made absolute)
    for f in corpus("config"):
        p = write("config_" + os.path.basename(f), open(f).read().replace("@SRC@", src))
        # the message names the config, or the file of it that is bad
        named = tuple([p] + re.findall(r"(?:urdf|limits|object): (/\S+)", open(p).read()))
        cases.append(Case("Bad configs (tests/fuzz/corpus/config/bad-*)", os.path.basename(f),
                          ["plan", "--config", p], "error", needle=named))
    # URDFs through a config
    for f in corpus("urdf"):
        p = config_with("urdf_" + os.path.basename(f) + ".yaml", "urdf: " + urdf, "urdf: " + f)
        cases.append(Case("Bad URDFs (tests/fuzz/corpus/urdf/bad-*)", os.path.basename(f),
                          ["plan", "--config", p], "error", needle=f))
    deep = write("deep.urdf", open(urdf).read().replace("</robot>", "<x>" * 1000000 + "</x>" * 1000000 + "</robot>"))
    cases.append(Case("Bad URDFs (generated)", "1e6 nested elements (was a stack overflow)",
                      ["plan", "--config", config_with("deep_urdf.yaml", "urdf: " + urdf, "urdf: " + deep)],
                      "error", needle="nested"))
    for f in corpus("limits"):
        p = config_with("limits_" + os.path.basename(f), "limits: " + limits, "limits: " + f)
        cases.append(Case("Bad limits YAML (tests/fuzz/corpus/limits/bad-*)", os.path.basename(f),
                          ["plan", "--config", p], "error", needle=f))
    for f in corpus("object"):
        p = config_with("object_" + os.path.basename(f), "object: " + obj, "object: " + f)
        cases.append(Case("Bad objects (tests/fuzz/corpus/object/bad-*)", os.path.basename(f),
                          ["plan", "--config", p], "error", needle=f))

    # special files
    fifo = os.path.join(work, "fifo")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    special = [("/dev/zero as the URDF", config_with("sp_urdf_zero.yaml", "urdf: " + urdf, "urdf: /dev/zero"), "/dev/zero"),
               ("a FIFO as the object", config_with("sp_obj_fifo.yaml", "object: " + obj, "object: " + fifo), "FIFO"),
               ("a FIFO as the URDF", config_with("sp_urdf_fifo.yaml", "urdf: " + urdf, "urdf: " + fifo), "FIFO"),
               ("/dev/zero as the config", "/dev/zero", "/dev/zero"),
               ("a directory as the config", work, "directory")]
    for name, cfg, needle in special[:2] if quick else special:
        cases.append(Case("Special files as inputs", name, ["plan", "--config", cfg], "error", needle=needle))
    big = os.path.join(work, "big.yaml")
    with open(big, "w") as f:
        f.write(ball + "\n#" + "x" * (5 << 20) + "\n")
    cases.append(Case("Special files as inputs", "a 5 MiB config (limit 4 MiB)", ["plan", "--config", big], "error",
                      needle="MiB"))

    # targets
    cases.append(Case("Targets", "target in the table (panda_ball)", ["plan", "--config", ball_cfg, "--target", "0.25,0.25,-0.3"],
                      "infeasible", needle="mounting surface"))
    if not quick:
        cases.append(Case("Targets", "target in the table (panda_box)",
                          ["plan", "--config", os.path.join(src, "configs/panda_box.yaml"), "--target", "0.25,0.25,-0.3"],
                          "infeasible", needle="mounting surface"))
        cases.append(Case("Targets", "target 1e7 m away", ["plan", "--config", ball_cfg, "--target", "1e7,0,-0.2"], "error",
                          needle="100 m"))
        cases.append(Case("Targets", "target nan", ["plan", "--config", ball_cfg, "--target", "nan,0.3,-0.2"], "error",
                          needle="target"))

    # CLI arguments (tests/unit/test_cli_args.cpp's cases)
    q = "0,-0.3,0,-2.2,0,2.0,0.785"
    never = os.path.join(work, "never_written.csv")
    args = [(["plan", "--config", ball_cfg, "--target", ""], "--target"),
            (["bench", "plan", "--config", ball_cfg, "--targets", "0"], "--targets"),
            (["plan", "--config", ball_cfg, "--state", ""], "--state"),
            (["simulate", "--config", ball_cfg, "--target", ""], "--target"),
            (["bench", "plan", "--config", ball_cfg, "--targets", "-1"], "--targets"),
            (["bench", "plan", "--config", ball_cfg, "--targets", "2e9"], "--targets"),
            (["bench", "plan", "--config", ball_cfg, "--replan-steps", "0"], "--replan-steps"),
            (["build", "hedgehog", "--config", ball_cfg, "--samples", "0"], "--samples"),
            (["trajectory", "--config", ball_cfg, "--from", q, "--to", q, "--dt", "1e-12"], "--dt"),
            (["trajectory", "--config", ball_cfg, "--from", q, "--to", q, "--dt", "nan"], "--dt"),
            (["make-throw-log", "--out", never, "--speed-noise", "nan"], "--speed-noise"),
            (["make-throw-log", "--out", never, "--distance-noise", "inf"], "--distance-noise"),
            (["plan", "--config", ball_cfg, "--targets", "/tmp"], "directory")]
    for a, needle in args[:2] if quick else args:
        label = " ".join(os.path.basename(x) if x.startswith("/") else (x or "''") for x in a)
        cases.append(Case("CLI arguments", label, a, "error", needle=needle))

    # plugins: a renamed copy of a plugin on THROWKIT_PLUGIN_PATH
    plugdir = os.path.join(work, "plugins_dup")
    os.makedirs(plugdir, exist_ok=True)
    build = os.path.dirname(os.path.dirname(os.path.abspath(cli)))
    libs = sorted(glob.glob(os.path.join(build, "**", "libthrowkit_flight_gravity*.so"), recursive=True))
    if libs:
        shutil.copy(libs[0], os.path.join(plugdir, "librenamed_copy.so"))
        cases.append(Case("Plugins", "renamed copy of flight/gravity on THROWKIT_PLUGIN_PATH",
                          ["plan", "--config", ball_cfg], "error", needle="librenamed_copy.so",
                          env={"THROWKIT_PLUGIN_PATH": plugdir}))
    garbage = os.path.join(work, "plugins_garbage")
    os.makedirs(garbage, exist_ok=True)
    with open(os.path.join(garbage, "libnot_a_plugin.so"), "w") as f:
        f.write("not an ELF file\n")
    if not quick:
        cases.append(Case("Plugins", "a non-library .so on THROWKIT_PLUGIN_PATH", ["plugins"], "warning",
                          needle="libnot_a_plugin.so", env={"THROWKIT_PLUGIN_PATH": garbage}))
    return cases


def cache_cases(src, work, seed, quick):
    """Corrupted cache files: each case gets a fresh copy of the seed cache with its BRT files
    damaged; the plan must rebuild them with a warning and succeed."""
    cases = []
    if not seed or not os.path.isdir(seed):
        return cases
    ball_cfg = os.path.join(src, "configs/panda_ball.yaml")

    def damaged(name, how):
        d = os.path.join(work, "cache_" + name)

        def setup():
            shutil.rmtree(d, ignore_errors=True)
            shutil.copytree(seed, d)
            for f in glob.glob(os.path.join(d, "brt-*.bin")):
                how(f)
        return d, setup

    def flip(f):
        with open(f, "r+b") as h:
            h.seek(-5, 2)
            b = h.read(1)
            h.seek(-5, 2)
            h.write(bytes([b[0] ^ 0xFF]))

    def truncate(f):
        os.truncate(f, os.path.getsize(f) // 2)

    def fifo(f):
        os.remove(f)
        os.mkfifo(f)

    def directory(f):
        os.remove(f)
        os.mkdir(f)

    kinds = [("a flipped byte (checksum mismatch)", "flip", flip), ("truncated to half", "truncate", truncate),
             ("a FIFO in place of the file", "fifo", fifo), ("a directory in place of the file", "dir", directory)]
    for label, name, how in kinds[:1] if quick else kinds:
        d, setup = damaged(name, how)
        cases.append(Case("Cache files (BRT of panda_ball)", label, ["plan", "--config", ball_cfg], "warning",
                          env={"THROWKIT_CACHE_DIR": d}, setup=setup))
    return cases


def controls(src, quick):
    cfgs = ["panda_ball.yaml"] if quick else ["panda_ball.yaml", "panda_box.yaml", "panda_ball_robust.yaml"]
    return [Case("Good controls (must still plan)", c, ["plan", "--config", os.path.join(src, "configs", c)], "ok")
            for c in cfgs]


COLS = ["expected", "unclear", "crash", "hang", "wrong success", "other"]


def table(results):
    classes = []
    for case, outcome, *_ in results:
        if case.cls not in classes:
            classes.append(case.cls)
    lines = ["| Input class | Cases | Expected outcome | Unclear message | Crash | Hang | Wrong success | Other |",
             "|---|---|---|---|---|---|---|---|"]
    for cls in classes:
        rows = [r for r in results if r[0].cls == cls]
        counts = [sum(1 for r in rows if r[1] == c) for c in COLS]
        lines.append("| %s | %d | %s |" % (cls, len(rows), " | ".join(str(c) for c in counts)))
    tot = [sum(1 for r in results if r[1] == c) for c in COLS]
    lines.append("| **All** | **%d** | %s |" % (len(results), " | ".join("**%d**" % c for c in tot)))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cli", required=True)
    ap.add_argument("--src", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--work", default="")
    ap.add_argument("--cache-seed", default="", help="test cache to copy for the cache cases (e.g. build/test_cache)")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--write", action="store_true", help="rewrite the table in docs/reliability.md")
    ap.add_argument("--timeout", type=float, default=60)
    a = ap.parse_args()
    src = os.path.abspath(a.src)
    cli = os.path.abspath(a.cli)
    work = os.path.abspath(a.work or os.path.join(os.path.dirname(os.path.dirname(cli)), "reliability_table"))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ)
    env.pop("THROWKIT_PLUGIN_PATH", None)
    cases = controls(src, a.quick) + build_cases(src, work, cli, a.quick) + cache_cases(src, work, a.cache_seed, a.quick)
    results = []
    t0 = time.time()
    for i, c in enumerate(cases):
        outcome, rc, dt, msg = run(cli, c, a.timeout, env)
        results.append((c, outcome, rc, dt, msg))
        first = msg.splitlines()[-1][:160] if msg else ""
        print("[%3d/%d] %-13s exit %4s %5.1f s  %s: %s%s" % (i + 1, len(cases), outcome, rc, dt, c.cls, c.name,
                                                          "" if outcome == "expected" else "\n        " + first),
              flush=True)
    total = time.time() - t0
    t = table(results)
    print("\n" + t + "\n\n%d cases in %.0f s" % (len(results), total))
    if a.write:
        doc = os.path.join(src, "docs/reliability.md")
        text = open(doc).read()
        stamp = ("\n_%d cases, %s mode, %.0f s; `/usr/bin/python3 tools/reliability_table.py --cli build/bin/throwkit "
                 "--cache-seed build/test_cache --write`_\n" % (len(results), "quick" if a.quick else "full", total))
        block = BEGIN + "\n" + t + "\n" + stamp + END
        if BEGIN in text and END in text:
            text = text[:text.index(BEGIN)] + block + text[text.index(END) + len(END):]
        else:
            text = text.rstrip("\n") + "\n\n" + block + "\n"
        open(doc, "w").write(text)
        print("wrote " + doc)
    bad = [r for r in results if r[1] in ("crash", "hang", "wrong success")]
    for c, outcome, rc, dt, msg in bad:
        print("FAIL: %s: %s: %s (exit %s): %s" % (c.cls, c.name, outcome, rc, msg[-300:]))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
