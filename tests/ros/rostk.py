"""Shared helpers of the ROS tests (run by run_ros_test.sh, which starts roscore and the node)."""
import json
import math
import os
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import rospy
import yaml

ROOT = os.environ["THROWKIT_ROOT"]
BIN = os.environ["THROWKIT_BIN"]
CONFIG = os.environ["THROWKIT_CONFIG"]
NODE = "/throwkit_node"
failures = []


def check(ok, what):
    """Records a failed check (with its input in `what`) and prints every check."""
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def finish():
    node_alive()
    if failures:
        print(f"{len(failures)} check(s) failed", flush=True)
        sys.exit(1)
    print("all checks passed", flush=True)


def node_alive():
    pid = int(os.environ["THROWKIT_NODE_PID"])
    try:
        os.kill(pid, 0)
        alive = True
    except OSError:
        alive = False
    check(alive, f"throwkit_node (pid {pid}) is still running")
    return alive


def wait_for_node(timeout=40.0):
    """Waits for every service of the node (the setup loads first: BRT and hedgehog from cache)."""
    t0 = time.time()
    for s in ("plan_throw", "pose_plan", "arm", "run_sequence"):
        rospy.wait_for_service(f"{NODE}/{s}", timeout=max(1.0, timeout - (time.time() - t0)))
    print(f"node ready after {time.time() - t0:.1f} s", flush=True)


def cli(*args):
    """Runs the throwkit CLI; returns (exit code, parsed JSON of stdout)."""
    r = subprocess.run([BIN, *args], cwd=ROOT, capture_output=True, text=True, timeout=120)
    try:
        return r.returncode, json.loads(r.stdout)
    except json.JSONDecodeError:
        raise RuntimeError(f"throwkit {' '.join(args)}: exit {r.returncode}, stdout not JSON: {r.stdout[:300]} {r.stderr[:300]}")


def config_yaml():
    with open(os.path.join(ROOT, CONFIG)) as f:
        return yaml.safe_load(f)


def robot_limits():
    """Joint limits read independently of the library: position and velocity from the URDF,
    acceleration from the limits YAML (both named by the config)."""
    cfg = config_yaml()
    base = os.path.dirname(os.path.join(ROOT, CONFIG))
    robot = cfg["robot"]
    urdf = ET.parse(os.path.normpath(os.path.join(base, robot["urdf"]))).getroot()
    with open(os.path.normpath(os.path.join(base, robot["limits"]))) as f:
        lim = yaml.safe_load(f)
    names, lo, hi, vel = [], [], [], []
    for j in urdf.findall("joint"):
        if j.get("type") not in ("revolute", "prismatic"):
            continue
        l = j.find("limit")
        names.append(j.get("name"))
        lo.append(float(l.get("lower")))
        hi.append(float(l.get("upper")))
        vel.append(float(l.get("velocity")))
    return {"names": names, "lo": lo, "hi": hi, "vel": vel, "acc": lim["acceleration"]}


def trajectory_within_limits(traj, lim, tol=1e-6):
    """'' when every sample is within the position, velocity and acceleration limits, else the
    first violation."""
    idx = [lim["names"].index(n) for n in traj.joint_names]
    for k, p in enumerate(traj.points):
        for i, j in enumerate(idx):
            q, qd, qdd = p.positions[i], p.velocities[i], p.accelerations[i]
            if not (lim["lo"][j] - tol <= q <= lim["hi"][j] + tol):
                return f"sample {k} joint {traj.joint_names[i]}: q = {q} outside [{lim['lo'][j]}, {lim['hi'][j]}]"
            if abs(qd) > lim["vel"][j] + tol:
                return f"sample {k} joint {traj.joint_names[i]}: |qd| = {abs(qd)} > {lim['vel'][j]}"
            if abs(qdd) > lim["acc"][j] + tol:
                return f"sample {k} joint {traj.joint_names[i]}: |qdd| = {abs(qdd)} > {lim['acc'][j]}"
    return ""


def finite(x):
    return all(math.isfinite(v) for v in x)
