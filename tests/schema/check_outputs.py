#!/usr/bin/env python3
"""Runs every throwkit command that writes JSON on small inputs and validates each output against
its schema in schema/ (JSON Schema 2020-12, python3-jsonschema). Also checks what a schema cannot
express (array lengths tied to joint_names, the CSV header of `plan --csv`), that the schema enums
match the names in core/src/status.cpp, and that the validator rejects broken plans (so this test
can fail). Usage: check_outputs.py CLI SOURCE_DIR WORK_DIR"""
import concurrent.futures
import copy
import json
import os
import re
import subprocess
import sys
import time

try:
    import jsonschema
except ImportError:
    print("SKIP: python3-jsonschema is not installed for " + sys.executable + " (scripts/install-deps.sh)")
    sys.exit(77)

CLI, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
SCHEMA_DIR = os.path.join(SRC, "schema")
os.makedirs(WORK, exist_ok=True)
failures = []


def fail(what):
    failures.append(what)
    print("FAIL: " + what)


def schema(name):
    with open(os.path.join(SCHEMA_DIR, name + ".schema.json")) as f:
        s = json.load(f)
    jsonschema.Draft202012Validator.check_schema(s)
    return s


def validator(name):
    s = schema(name)
    # plan.schema.json is referenced by URI from the other schemas' $refs if they use it
    store = {schema("plan")["$id"]: schema("plan")}
    return jsonschema.Draft202012Validator(s, resolver=jsonschema.RefResolver.from_schema(s, store=store))


def errors(name, doc):
    return sorted(validator(name).iter_errors(doc), key=lambda e: list(e.path))


def validate(name, doc, what):
    errs = errors(name, doc)
    for e in errs[:5]:
        fail("%s: %s at %s" % (what, e.message[:300], "/".join(str(p) for p in e.path)))
    return not errs


def run(args, codes=(0,)):
    t0 = time.time()
    p = subprocess.run([CLI] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    dt = time.time() - t0
    if p.returncode not in codes:
        fail("throwkit %s: exit %d (expected %s): %s" % (" ".join(args), p.returncode, codes, p.stderr[-500:]))
        return None, p.returncode, dt
    return p.stdout, p.returncode, dt


def cfg(name):
    return os.path.join(SRC, "configs", name)


def check_plan(path_json, path_csv, what, feasible_expected=None):
    with open(path_json) as f:
        j = json.load(f)
    if not validate("plan", j, what):
        return j
    if feasible_expected is not None and j["feasible"] != feasible_expected:
        fail("%s: feasible = %s, expected %s" % (what, j["feasible"], feasible_expected))
    names = j["joint_names"]
    if any(re.fullmatch(r"q\d+", n) for n in names):
        fail("%s: placeholder joint names %s" % (what, names))
    if not j["feasible"]:
        return j
    tr = j["trajectory"]
    n = len(names)
    base = "base" in tr
    arm = n - (2 if base else 0)
    if base and names[-2:] != ["base_x", "base_y"]:
        fail("%s: mobile base joints not named base_x, base_y: %s" % (what, names))
    if len(j["release"]["q"]) != n or len(j["release"]["qd"]) != n:
        fail("%s: release q/qd have %d/%d entries, joint_names %d" % (what, len(j["release"]["q"]), len(j["release"]["qd"]), n))
    samples = len(tr["t"])
    for key in ("q", "qd", "qdd"):
        if len(tr[key]) != samples or any(len(r) != arm for r in tr[key]):
            fail("%s: trajectory.%s is not %d x %d" % (what, key, samples, arm))
    for key in ("base", "base_qd"):
        if base and len(tr[key]) != samples:
            fail("%s: trajectory.%s has %d rows, t %d" % (what, key, len(tr[key]), samples))
    if not tr["release_index"] < samples:
        fail("%s: release_index %d beyond %d samples" % (what, tr["release_index"], samples))
    for key in ("tool", "object_centre"):
        if len(j["tool_path"][key]) != samples:
            fail("%s: tool_path.%s has %d points, trajectory.t %d" % (what, key, len(j["tool_path"][key]), samples))
    fl = j["flight"]
    if not (len(fl["t"]) == len(fl["position"]) == len(fl["velocity"])):
        fail("%s: flight t/position/velocity lengths differ" % what)
    if abs(fl["t"][0] - j["release"]["time"]) > 1e-6 or abs(fl["t"][-1] - j["release"]["time"] - fl["flight_time"]) > 2e-6:
        fail("%s: flight.t does not run from the release over flight_time" % what)
    if max(abs(a - b) for a, b in zip(fl["position"][-1], j["predicted_landing"])) > 2e-6:
        fail("%s: the flight does not end at predicted_landing" % what)
    # the CSV header names the joints, then their velocities
    with open(path_csv) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    expected = ["t"] + names + [x + "_qd" for x in names]
    if header != expected:
        fail("%s: CSV header %s, expected %s" % (what, header, expected))
    if len(lines) - 1 != samples or any(len(l.split(",")) != len(expected) for l in lines[1:]):
        fail("%s: CSV has %d rows of data, JSON %d samples (or a ragged row)" % (what, len(lines) - 1, samples))
    else:
        ri = tr["release_index"]
        row = [float(x) for x in lines[1 + ri].split(",")]
        json_row = [tr["t"][ri]] + tr["q"][ri] + (tr["base"][ri] if base else []) + tr["qd"][ri] + \
            (tr["base_qd"][ri] if base else [])
        if row != json_row:
            fail("%s: CSV row %d %s != JSON sample %s" % (what, ri, row, json_row))
        if any("e" in x for l in lines[1:] for x in l.split(",")):
            fail("%s: CSV numbers with an exponent" % what)
    long = unrounded(j)
    if long:
        fail("%s: unrounded numbers %s" % (what, long[:3]))
    return j


def unrounded(j, decimals=6, path=""):
    """Numbers printed with more decimals than the output promises (6; keys ending in _ms: 3)."""
    out = []
    if isinstance(j, float):
        if round(j, decimals) != j:  # Python's round gives the double nearest to the decimal, as round_to
            out.append("%s=%r" % (path, j))
    elif isinstance(j, list):
        for k, e in enumerate(j):
            out += unrounded(e, decimals, "%s[%d]" % (path, k))
    elif isinstance(j, dict):
        for k, e in j.items():
            out += unrounded(e, 3 if k.endswith("_ms") or decimals == 3 else decimals, path + "/" + k)
    return out


def plan_case(name, config, extra, codes, feasible):
    out = os.path.join(WORK, name + ".json")
    csv = os.path.join(WORK, name + ".csv")
    for p in (out, csv):
        if os.path.exists(p):
            os.remove(p)
    stdout, code, dt = run(["plan", "--config", cfg(config), "--json", "--out", out, "--csv", csv] + extra, codes)
    if stdout is None:
        return name, None, dt
    j = check_plan(out, csv, "plan " + name, feasible)
    if json.loads(stdout) != j:
        fail("plan %s: --json and --out differ" % name)
    return name, j, dt


def json_case(name, schema_name, args, codes=(0,), from_file=None):
    stdout, code, dt = run(args, codes)
    if stdout is None:
        return name, None, dt
    try:
        if from_file:
            with open(from_file) as f:
                j = json.load(f)
        else:
            j = json.loads(stdout)
    except (ValueError, OSError) as e:
        fail("%s: not JSON: %s" % (name, e))
        return name, None, dt
    if schema_name == "hedgehog_export" and len(j.get("cells", [])) > 300:
        j["cells"] = j["cells"][::len(j["cells"]) // 300]  # every k-th cell: validating 3 MB takes long
    validate(schema_name, j, name)
    long = unrounded(j, 9 if schema_name == "robot_fk" else 6)
    if long:
        fail("%s: unrounded numbers %s" % (name, long[:3]))
    return name, j, dt


def enums_match_status_cpp():
    with open(os.path.join(SRC, "core", "src", "status.cpp")) as f:
        src = f.read()
    found = {
        "status": re.findall(r'\{PlanStatus::\w+, "(\w+)"\}', src),
        "quantity": re.findall(r'case Quantity::\w+: return "(\w+)"', src),
        "stage": re.findall(r'case Stage::\w+: return "(\w+)"', src),
        "part": [p for p in re.findall(r'case MotionPart::\w+: return "(\w+)"', src) if p != "none"],
    }
    defs = schema("plan")["$defs"]
    for key, names in found.items():
        if not names or sorted(names) != sorted(defs[key]["enum"]):
            fail("schema/plan.schema.json $defs.%s.enum %s != status.cpp %s" % (key, defs[key]["enum"], names))


def negative_checks(plan):
    """The validator must reject broken plans: otherwise this test could not fail."""
    broken = []
    b = copy.deepcopy(plan); del b["status"]; broken.append(("missing status", b))
    b = copy.deepcopy(plan); b["status"] = "feasible"; broken.append(("unknown status name", b))
    b = copy.deepcopy(plan); b["status"] = "no_candidate"; broken.append(("feasible with a failure status", b))
    b = copy.deepcopy(plan); del b["release"]["time"]; broken.append(("missing release.time", b))
    b = copy.deepcopy(plan); b["release"]["position"] = [0, 0]; broken.append(("2-vector position", b))
    b = copy.deepcopy(plan); b["rejections"] = [{"stage": "proposal", "source": "x", "quantity": "speed",
                                                 "count": 1, "detail": ""}]; broken.append(("unknown quantity", b))
    b = copy.deepcopy(plan); b["trajectory"]["q"] = "none"; broken.append(("wrong type", b))
    b = copy.deepcopy(plan); b["extra_field"] = 1; broken.append(("unknown field", b))
    b = copy.deepcopy(plan); b["feasible"] = False; b["status"] = "no_candidate"; broken.append(("infeasible with a trajectory", b))
    b = copy.deepcopy(plan); del b["schema_version"]; broken.append(("missing schema_version", b))
    for what, doc in broken:
        if not errors("plan", doc):
            fail("the plan schema accepts a broken plan (%s)" % what)


def learned_negative_checks(results):
    """The learned-model schemas must reject broken outputs too, and --network must add its block."""
    net = results.get("fit_launch_network")
    if net is not None:
        if not all("network" in m for m in net["models"]):
            fail("fit-launch --network: a model without its network block")
        b = copy.deepcopy(net); b["models"][0]["network"]["better"] = "both"
        if not errors("fit_launch", b):
            fail("the fit_launch schema accepts network.better = 'both'")
        b = copy.deepcopy(net); del b["models"][0]["network"]["rmse"]
        if not errors("fit_launch", b):
            fail("the fit_launch schema accepts a network without rmse")
    plain = results.get("fit_launch")
    if plain is not None and any("network" in m for m in plain["models"]):
        fail("fit-launch without --network prints a network block")
    ff = results.get("fit_flight")
    if ff is not None:
        for key in ("drag_coefficient", "schema_version"):
            b = copy.deepcopy(ff); del b[key]
            if not errors("fit_flight", b):
                fail("the fit_flight schema accepts an output without %s" % key)
        b = copy.deepcopy(ff); b["drag_coefficient"] = -0.1
        if not errors("fit_flight", b):
            fail("the fit_flight schema accepts a negative drag coefficient")
    fd = results.get("fit_delay")
    if fd is not None:
        if fd["form"] != "timestamps" or fd["throws"] != 5 or abs(fd["delay"]["median"] - 0.08) > 1e-9:
            fail("fit-delay on five timestamps: form %s, %s throws, median %s (expected timestamps, 5, 0.08)"
                 % (fd["form"], fd["throws"], fd["delay"]["median"]))
        b = copy.deepcopy(fd); b["form"] = "video"
        if not errors("fit_delay", b):
            fail("the fit_delay schema accepts form 'video'")
        b = copy.deepcopy(fd); del b["window"]["nominal"]
        if not errors("fit_delay", b):
            fail("the fit_delay schema accepts a window without nominal")


def main():
    t0 = time.time()
    enums_match_status_cpp()
    _, plugins, _ = json_case("plugins", "plugins", ["plugins", "--json"])
    kinds = {p["kind"] for p in (plugins or {}).get("plugins", [])}
    if plugins is not None and not {"flight", "feasibility", "trajectory", "effector"} <= kinds:
        fail("plugins --json lists kinds %s" % sorted(kinds))
    have_sim = "sim" in kinds
    configs = sorted(c for c in os.listdir(os.path.join(SRC, "configs"))
                     if c.endswith(".yaml") and c != "pneumatic_sequence_poses.yaml")
    # panda_box_robust.yaml: its default_target ends in exit 1 (a NaN trajectory target) on main at
    # the time of writing; the schema is checked on a target it plans.
    extra = {"panda_box_robust.yaml": ["--target", "1.1,-0.3,-0.2"]}
    jobs = [("plan_" + c[:-5], plan_case, ("plan_" + c[:-5], c, extra.get(c, []), (0,), True)) for c in configs]
    jobs.append(("plan_far", plan_case, ("plan_far", "panda_ball.yaml", ["--target", "4,0,-0.2"], (2,), False)))
    wtraj = os.path.join(WORK, "table1")
    wpert = os.path.join(WORK, "perturbations")
    wseeds = os.path.join(WORK, "table1_seeds")
    delay_csv = os.path.join(WORK, "fit_delay_timestamps.csv")
    with open(delay_csv, "w") as f:  # gripper timestamps of five throws (the fit-delay input form without a simulator)
        f.write("throw,t_command,t_open\nA,1.0,1.05\nB,2.0,2.10\nC,3.0,3.08\nD,4.0,4.12\nE,5.0,5.07\n")
    q0 = "0,-0.3,0,-2.0,0,1.8,0.8"
    q1 = "0.5,-0.1,0.2,-1.6,0.1,1.6,0.6"
    other = [
        ("build_brt", "brt", ["build", "brt", "--config", cfg("panda_ball.yaml"), "--json"]),
        ("build_hedgehog", "hedgehog_build", ["build", "hedgehog", "--config", cfg("panda_ball.yaml"), "--json"]),
        ("robot_fk", "robot_fk", ["robot", "fk", os.path.join(SRC, "robots/panda/panda.urdf"), "--q", q0, "--json"]),
        ("trajectory", "trajectory", ["trajectory", "--config", cfg("panda_ball.yaml"), "--from", q0, "--to", q1,
                                      "--dt", "0.05", "--json"]),
        ("sequence", "sequence", ["sequence", "--config", cfg("panda_pneumatic_pollen.yaml"), "--poses",
                                  cfg("pneumatic_sequence_poses.yaml"), "--json"], (0, 2)),
        ("hedgehog_export", "hedgehog_export", ["hedgehog", "export", "--config", cfg("panda_ball.yaml"), "--format",
                                                "json", "--no-progress"]),
        ("fit_launch", "fit_launch", ["fit-launch", "--log", os.path.join(SRC, "data/pneumatic/synthetic_throw_log.csv"),
                                      "--json"]),
        ("fit_launch_network", "fit_launch", ["fit-launch", "--log",
                                              os.path.join(SRC, "data/pneumatic/synthetic_throw_log.csv"), "--network", "--json"]),
        ("fit_flight", "fit_flight", ["fit-flight", "--tracks", os.path.join(SRC, "data/learning/ball_tracks_synthetic.csv"),
                                      "--object", os.path.join(SRC, "objects/ball.yaml"), "--json"]),
        ("fit_delay", "fit_delay", ["fit-delay", "--landings", delay_csv, "--object", os.path.join(SRC, "objects/ball.yaml"),
                                    "--json"]),
        ("bench_plan", "bench_plan", ["bench", "plan", "--config", cfg("panda_ball.yaml"), "--targets", "3",
                                      "--replan-steps", "3", "--json"]),
    ]
    if have_sim:
        other += [
            ("simulate", "simulate", ["simulate", "--config", cfg("panda_ball.yaml"), "--trials", "2", "--details", "--json"]),
            ("simulate_far", "simulate", ["simulate", "--config", cfg("panda_ball.yaml"), "--target", "4,0,-0.2", "--json"], (2,)),
            ("table1", "table1", ["bench", "table1", "--configs", cfg("panda_ball.yaml"), "--throws", "2", "--out", wtraj, "--json"]),
            ("table1_seeds", "table1_seeds", ["bench", "table1", "--configs", cfg("panda_ball.yaml"), "--seeds", "2",
                                              "--throws", "1", "--out", wseeds, "--json"]),
            ("perturbations", "perturbations", ["bench", "perturbations", "--configs", cfg("panda_ball.yaml"),
                                                "--targets", "1", "--out", wpert, "--json"]),
        ]
    else:
        print("SKIP simulate, bench table1, bench perturbations: no simulator plugin loaded (MuJoCo not built)")
    for o in other:
        jobs.append((o[0], json_case, (o[0], o[1], o[2], o[3] if len(o) > 3 else (0,))))
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        futs = {pool.submit(fn, *args): name for name, fn, args in jobs}
        for fut in concurrent.futures.as_completed(futs):
            name, j, dt = fut.result()
            results[name] = j
            print("%-34s %5.1f s %s" % (name, dt, "ok" if j is not None else "no output"))
    if have_sim:  # the files the bench commands write
        for name, f in (("table1", os.path.join(wtraj, "table1.json")),
                        ("table1_seeds", os.path.join(wseeds, "table1_seeds.json")),
                        ("table1", os.path.join(wseeds, "seed2", "table1.json")), ("perturbations", os.path.join(wpert, "perturbations.json"))):
            with open(f) as fh:
                validate(name, json.load(fh), f)
    ok = results.get("plan_panda_ball")
    if ok is None:
        fail("no feasible panda_ball plan for the negative checks")
    else:
        negative_checks(ok)
    learned_negative_checks(results)
    kairos = results.get("plan_kairos_panda_ball")
    if kairos is not None and kairos["joint_names"][-2:] != ["base_x", "base_y"]:
        fail("kairos plan: joint_names %s" % kairos["joint_names"])
    print("%d outputs checked in %.1f s; %d failure(s)" % (len(jobs), time.time() - t0, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
