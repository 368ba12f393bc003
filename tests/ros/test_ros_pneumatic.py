"""Pneumatic tool topics (run by run_ros_test.sh with a configs/panda_pneumatic_*.yaml):
plan_throw's pressure, valve time and tool pose against `throwkit plan --json`, the 0-10 V
set-point against the tool YAML's linear map [D4.5 3.1], and run_sequence's valve topics in the
order and at the times of `throwkit sequence --json`, with the plan's pressure."""
import os
import threading
import time

import rospy
import yaml
from geometry_msgs.msg import PointStamped
from std_msgs.msg import Empty, Float32
from throwkit_ros.srv import PlanThrow, PlanThrowRequest, RunSequence, RunSequenceRequest
from trajectory_msgs.msg import JointTrajectory

import rostk
from rostk import check

rospy.init_node("test_ros_pneumatic", anonymous=True)
rostk.wait_for_node()
plan = rospy.ServiceProxy("/throwkit_node/plan_throw", PlanThrow)
run = rospy.ServiceProxy("/throwkit_node/run_sequence", RunSequence)
POSES = "configs/pneumatic_sequence_poses.yaml"

# the tool's voltage map, read from its YAML (not through the library)
cfg = rostk.config_yaml()
tool_file = os.path.normpath(os.path.join(rostk.ROOT, os.path.dirname(rostk.CONFIG), cfg["plugins"]["effector"]["params"]["tool"]))
with open(tool_file) as f:
    tool = yaml.safe_load(f)
v0, v1 = tool["voltage_range"]


def volts(p):
    return v0 + (v1 - v0) * p / tool["max_pressure_bar"]


# --- plan_throw: the pneumatic command equals the CLI's
rc, ref = rostk.cli("plan", "--json", "--config", rostk.CONFIG)
check(rc == 0 and ref["status"] == "ok", f"throwkit plan --json: exit {rc}, status {ref['status']}")
req = PlanThrowRequest()
req.target = PointStamped()
req.target.header.frame_id = "panda_link0"
req.target.point.x, req.target.point.y, req.target.point.z = ref["target"]
res = plan(req)
c = res.command
pn = ref["pneumatic"]
check(res.status == "ok" and c.kind == "pneumatic_push", f"plan_throw: status {res.status!r}, kind {c.kind!r}, reason {res.reason!r}")
check(abs(c.pressure_bar - pn["pressure_bar"]) <= 1e-4 * max(1.0, pn["pressure_bar"]), f"pressure {c.pressure_bar:.5f} bar == CLI {pn['pressure_bar']}")
check(abs(c.valve_ms - pn["valve_ms"]) <= 5e-4, f"valve time {c.valve_ms:.4f} ms == CLI {pn['valve_ms']}")
check(abs(c.pressure_voltage - volts(pn["pressure_bar"])) <= 1e-4, f"set-point {c.pressure_voltage:.5f} V == {v0} + ({v1} - {v0}) p / {tool['max_pressure_bar']} bar")
tp = (c.tool_pose.position.x, c.tool_pose.position.y, c.tool_pose.position.z)
check(max(abs(a - b) for a, b in zip(tp, pn["tool_pose"][:3])) <= 5e-7, f"tool pose position {tp} == CLI {pn['tool_pose'][:3]}")
check(abs(c.command_time - ref["command"]["time"]) <= 5e-7, f"valve (push) time {c.command_time} == CLI {ref['command']['time']}")
check(rostk.trajectory_within_limits(res.trajectory, rostk.robot_limits()) == "", "the move to the throw pose is within the limits")

# --- run_sequence, plan only: the schedule equals `throwkit sequence --json` plus the pressure set-point
rcs, seq = rostk.cli("sequence", "--json", "--config", rostk.CONFIG, "--poses", POSES)
check(rcs == 0 and seq["feasible"], f"throwkit sequence --json: exit {rcs}, feasible {seq.get('feasible')}")
t_plan = time.time()
plan_only = run(RunSequenceRequest(poses_file=POSES, play=False))
print(f"run_sequence (plan only) took {time.time() - t_plan:.2f} s", flush=True)
check(plan_only.status == "ok", f"run_sequence plan only: status {plan_only.status!r}, reason {plan_only.reason!r}")
mine = [(k, t) for k, t in zip(plan_only.command_kinds, plan_only.command_times) if k != "pressure"]
theirs = sorted([(cm["kind"], cm["time"]) for cm in seq["commands"]], key=lambda x: x[1])
check([k for k, _ in mine] == [k for k, _ in theirs] and max(abs(a[1] - b[1]) for a, b in zip(mine, theirs)) < 1e-6,
      f"the node's commands {mine} == the CLI's {theirs}")
push = next(cm for cm in seq["commands"] if cm["kind"] == "push")
move = next(s for s in seq["steps"] if s["name"] == "move_to_throw")
kinds = list(plan_only.command_kinds)
p_time = plan_only.command_times[kinds.index("pressure")]
check(abs(p_time - move["t_start"]) < 1e-6 and kinds.index("pressure") < kinds.index("push"),
      f"pressure set at the start of move_to_throw ({p_time:.3f} s == {move['t_start']}), before the push")
check(abs(plan_only.pressure_bar - push["pressure_bar"]) <= 1e-4 and abs(plan_only.pressure_voltage - volts(push["pressure_bar"])) <= 1e-4,
      f"sequence pressure {plan_only.pressure_bar:.4f} bar / {plan_only.pressure_voltage:.4f} V == CLI {push['pressure_bar']} bar / {volts(push['pressure_bar']):.4f} V")

# --- play: the topics fire in that order, at the scaled times, with the plan's pressure
events, lock = [], threading.Lock()


def recorder(kind):
    def cb(m):
        with lock:
            events.append((time.time(), kind, getattr(m, "data", None)))
    return cb


subs = [rospy.Subscriber(f"/throwkit_node/{k}", Empty, recorder(k), queue_size=50) for k in ("vacuum_on", "vacuum_off", "push", "gripper_close")]
subs += [rospy.Subscriber(f"/throwkit_node/{k}", Float32, recorder(k), queue_size=50) for k in ("pressure", "pressure_voltage")]
subs.append(rospy.Subscriber("/throwkit_node/trajectory", JointTrajectory, recorder("trajectory"), queue_size=50))
time.sleep(1.0)  # subscriptions connected
SCALE = 0.1
t_call = time.time()
played = run(RunSequenceRequest(poses_file=POSES, play=True, time_scale=SCALE))
check(played.status == "ok" and list(played.command_kinds) == kinds, f"run_sequence play: status {played.status!r}, same schedule")
deadline = t_call + played.total_time * SCALE + 3.0
while time.time() < deadline:
    with lock:
        n = sum(1 for e in events if e[1] != "trajectory")
    if n >= len(kinds) + 1:  # + the voltage topic
        break
    time.sleep(0.05)
time.sleep(0.2)
with lock:
    ev = sorted(events)
valves = [e for e in ev if e[1] not in ("trajectory", "pressure_voltage")]
expected = sorted(zip(played.command_times, played.command_kinds))
check(sorted(k for _, k, _ in valves) == sorted(k for _, k in expected), f"received {[k for _, k, _ in valves]}, expected {[k for _, k in expected]}")
# order: every command of an earlier time arrives before every command of a later one
groups = sorted(set(t for t, _ in expected))
rank = {k: groups.index(t) for t, k in expected}
order = [rank[k] for _, k, _ in valves if k in rank]
check(order == sorted(order), f"valve topics in the sequence's order (groups by time {order})")
if valves:
    t_first = valves[0][0] - expected[0][0] * SCALE
    worst = max(abs((te - t_first) - rank_t * SCALE) for (te, k, _), rank_t in
                ((v, next(t for t, kk in expected if kk == v[1])) for v in valves))
    print(f"valve topics within {worst * 1e3:.1f} ms of the scaled schedule (scale {SCALE})", flush=True)
    check(worst < 0.25, f"valve topics at the sequence's times x {SCALE} (largest offset {worst:.3f} s)")
pv = [d for _, k, d in ev if k == "pressure"]
vv = [d for _, k, d in ev if k == "pressure_voltage"]
check(len(pv) == 1 and abs(pv[0] - push["pressure_bar"]) <= 1e-4, f"~pressure {pv} bar == the plan's {push['pressure_bar']}")
check(len(vv) == 1 and abs(vv[0] - volts(push["pressure_bar"])) <= 1e-4, f"~pressure_voltage {vv} V == {volts(push['pressure_bar']):.4f}")
n_traj = sum(1 for e in ev if e[1] == "trajectory")
check(n_traj == len(seq["steps"]), f"one ~trajectory per step ({n_traj} == {len(seq['steps'])})")

# --- the armed loop with the pneumatic tool: box poses until the push; the valve topics fire at
# the final plan's command time with its pressure
from geometry_msgs.msg import PoseStamped  # noqa: E402
from throwkit_ros.msg import ThrowCommand  # noqa: E402
from throwkit_ros.srv import Arm, ArmRequest  # noqa: E402

rels = []
rospy.Subscriber("/throwkit_node/release", ThrowCommand, lambda m: rels.append((time.time(), m)), queue_size=100)
with lock:
    events.clear()
box_pub = rospy.Publisher("/box_pose", PoseStamped, queue_size=10)
while box_pub.get_num_connections() == 0:
    time.sleep(0.05)
time.sleep(0.3)
check(rospy.ServiceProxy("/throwkit_node/arm", Arm)(ArmRequest(arm=True)).ok, "arm (pneumatic)")
t_end = time.time() + 5.0
while time.time() < t_end:
    with lock:
        if any(k == "push" for _, k, _ in events):
            break
    bp = PoseStamped()
    bp.header.stamp = rospy.Time.now()
    bp.header.frame_id = "panda_link0"
    bp.pose.position.x, bp.pose.position.y, bp.pose.position.z = ref["target"]
    bp.pose.orientation.w = 1.0
    box_pub.publish(bp)
    time.sleep(0.01)
time.sleep(0.3)
with lock:
    ev = sorted(events)
kinds_seen = [k for _, k, _ in ev if k in ("vacuum_off", "push")]
check(sorted(kinds_seen) == ["push", "vacuum_off"], f"armed pneumatic throw: one vacuum_off and one push ({kinds_seen})")
if rels and kinds_seen:
    last = rels[-1][1]
    t_push = next(t for t, k, _ in ev if k == "push")
    due = last.header.stamp.to_sec() + last.command_time
    check(abs(t_push - due) < 0.1, f"push {1e3 * (t_push - due):.1f} ms from the final plan's command time (stamp + {last.command_time:.3f} s)")
    pressures = [(t, d) for t, k, d in ev if k == "pressure"]
    check(bool(pressures) and abs(pressures[-1][1] - last.pressure_bar) <= 1e-5 and pressures[-1][0] <= t_push,
          f"last ~pressure {pressures[-1][1] if pressures else None} bar == the final plan's {last.pressure_bar:.4f}, before the push")

# --- bad requests
for label, r, word in (("negative time_scale", RunSequenceRequest(poses_file=POSES, time_scale=-1), "time_scale"),
                       ("missing poses file", RunSequenceRequest(poses_file="configs/no_such_poses.yaml"), "no_such_poses")):
    out = run(r)
    check(out.status == "invalid_request" and word in out.reason, f"run_sequence {label}: {out.status!r}, {out.reason[:120]!r}")
rostk.finish()
