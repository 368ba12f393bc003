"""~plan_throw and ~pose_plan against `throwkit plan --json`, the robot's limits, and bad input
(run by run_ros_test.sh with configs/panda_ball.yaml)."""
import math

import rospy
from geometry_msgs.msg import PointStamped, PoseStamped
from sensor_msgs.msg import JointState
from throwkit_ros.srv import PlanThrow, PlanThrowRequest, PosePlan, PosePlanRequest

import rostk
from rostk import check

rospy.init_node("test_ros_plan", anonymous=True)
rostk.wait_for_node()
plan = rospy.ServiceProxy("/throwkit_node/plan_throw", PlanThrow)
pose_plan = rospy.ServiceProxy("/throwkit_node/pose_plan", PosePlan)
lim = rostk.robot_limits()
FRAME = "panda_link0"


def target_req(x, y, z, frame=FRAME):
    r = PlanThrowRequest()
    r.target = PointStamped()
    r.target.header.frame_id = frame
    r.target.point.x, r.target.point.y, r.target.point.z = x, y, z
    return r


# --- the default target: the same trajectory as the CLI, to the printed digits
rc, ref = rostk.cli("plan", "--json", "--config", rostk.CONFIG)
check(rc == 0 and ref["status"] == "ok", f"throwkit plan --json on the default target: exit {rc}, status {ref['status']}")
tx, ty, tz = ref["target"]
res = plan(target_req(tx, ty, tz))
check(res.status == "ok" and res.feasible and res.reason == "", f"plan_throw({tx}, {ty}, {tz}): status {res.status!r}, reason {res.reason!r}")
tr = res.trajectory
check(list(tr.joint_names) == ref["joint_names"], f"joint names {list(tr.joint_names)} == {ref['joint_names']}")
rt = ref["trajectory"]
check(len(tr.points) == len(rt["t"]), f"{len(tr.points)} samples == CLI {len(rt['t'])}")
worst_t = max(abs(p.time_from_start.to_sec() - t) for p, t in zip(tr.points, rt["t"]))
check(worst_t < 1e-9, f"sample times equal the CLI's (largest difference {worst_t:.3g} s)")
for key, field in (("q", "positions"), ("qd", "velocities"), ("qdd", "accelerations")):
    diff = [(k, i) for k, p in enumerate(tr.points) for i, v in enumerate(getattr(p, field)) if v != rt[key][k][i]]
    check(not diff, f"{field} equal the CLI's {key} at every sample" + (f" (first difference at sample, joint {diff[0]})" if diff else ""))
why = rostk.trajectory_within_limits(tr, lim)
check(why == "", f"plan_throw samples within the URDF/limits-file limits {why}")
c = res.command
check(c.kind == ref["command"]["kind"] == "finger_open", f"command kind {c.kind!r}")
for name, mine, theirs in (("release time", c.release_time, ref["release"]["time"]),
                           ("window begin", c.window_begin, ref["release"]["window"][0]),
                           ("window end", c.window_end, ref["release"]["window"][1]),
                           ("command (finger open) time", c.command_time, ref["command"]["time"]),
                           ("landing x", c.predicted_landing.x, ref["predicted_landing"][0])):
    check(abs(mine - theirs) <= 5e-7, f"{name} {mine} == CLI {theirs} (to 1e-6)")
check(c.header.frame_id == FRAME and tr.header.stamp == c.header.stamp, "trajectory and command share stamp and frame")

# --- the box pose form with a yaw, and an explicit start state
rb = PlanThrowRequest()
rb.use_box_pose = True
rb.box_pose.header.frame_id = FRAME
rb.box_pose.pose.position.x, rb.box_pose.pose.position.y, rb.box_pose.pose.position.z = tx, ty, tz
rb.box_pose.pose.orientation.w = 1.0
rb.start = JointState(name=list(reversed(ref["joint_names"])), position=list(reversed(ref["trajectory"]["q"][0])))
r2 = plan(rb)
check(r2.status == "ok" and [p.positions for p in r2.trajectory.points] == [p.positions for p in tr.points],
      f"box_pose form with yaw 0 and the start given in reversed joint order: same trajectory (status {r2.status})")

# --- out of range: no candidate, with a reason
rc5, ref5 = rostk.cli("plan", "--json", "--config", rostk.CONFIG, "--target", "5,0,-0.2")
far = plan(target_req(5.0, 0.0, -0.2))
check(far.status == "no_candidate" == ref5["status"] and not far.feasible and len(far.reason) > 10,
      f"target (5, 0, -0.2): status {far.status!r} (CLI {ref5['status']!r}), reason {far.reason!r}")
check(len(far.trajectory.points) == 0, "no trajectory for an infeasible target")

# --- bad requests: a status and a reason each, and the node stays up
nan = float("nan")
bad = {
    "NaN target": (target_req(nan, 0.3, -0.2), "invalid_request", "finite"),
    "infinite target": (target_req(0.9, float("inf"), -0.2), "invalid_request", "finite"),
    "unknown frame": (target_req(tx, ty, tz, frame="world"), "invalid_request", "panda_link0"),
    "empty frame": (target_req(tx, ty, tz, frame=""), "invalid_request", "frame_id"),
}
rq = PlanThrowRequest(use_box_pose=True)
rq.box_pose.header.frame_id = FRAME
rq.box_pose.pose.position.x = tx
bad["zero quaternion"] = (rq, "invalid_request", "unit quaternion")
rq2 = PlanThrowRequest(use_box_pose=True)
rq2.box_pose.header.frame_id = FRAME
rq2.box_pose.pose.position.x, rq2.box_pose.pose.orientation.x, rq2.box_pose.pose.orientation.w = tx, math.sin(0.2), math.cos(0.2)
bad["tilted box"] = (rq2, "invalid_request", "tilts")
for label, js in (("unknown joint", JointState(name=["elbow"], position=[0.0])),
                  ("names/positions mismatch", JointState(name=ref["joint_names"], position=[0.0])),
                  ("missing joint", JointState(name=ref["joint_names"][:3], position=[0.0] * 3)),
                  ("NaN joint", JointState(name=ref["joint_names"], position=[nan] * 7))):
    r = target_req(tx, ty, tz)
    r.start = js
    bad[label] = (r, "invalid_request", "start")
r = target_req(tx, ty, tz)
r.start = JointState(name=ref["joint_names"], position=[5.0] * 7)
bad["start outside the joint limits"] = (r, "invalid_query", "")
r = target_req(tx, ty, 1e9)
bad["target 1e9 m away"] = (r, "invalid_query", "")
for label, (req, status, word) in bad.items():
    try:
        out = plan(req)
        check(out.status == status and word in out.reason and not out.feasible,
              f"{label}: status {out.status!r} (expected {status!r}), reason {out.reason!r}")
    except rospy.ServiceException as e:
        check(False, f"{label}: service call failed: {e}")
again = plan(target_req(tx, ty, tz))
check(again.status == "ok" and len(again.trajectory.points) == len(tr.points), "the node still plans after the bad requests")

# --- pose_plan: the deliverable's request shape
def ps(x, y, z, qx=1.0, qy=0.0, qz=0.0, qw=0.0, frame=FRAME):
    p = PoseStamped()
    p.header.frame_id = frame
    p.pose.position.x, p.pose.position.y, p.pose.position.z = x, y, z
    p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w = qx, qy, qz, qw
    return p


def dist(a, b):
    return math.dist((a.position.x, a.position.y, a.position.z), (b.position.x, b.position.y, b.position.z))


cur, des = ps(0.45, -0.1, 0.35), ps(0.40, 0.30, 0.25)
pp = pose_plan(PosePlanRequest(current=cur, desired=des))
check(pp.status == "ok" and len(pp.poses) >= 2, f"pose_plan (0.45, -0.1, 0.35) -> (0.40, 0.30, 0.25): status {pp.status!r}, {len(pp.poses)} poses, reason {pp.reason!r}")
if pp.poses:
    check(dist(pp.poses[0].pose, cur.pose) < 1e-4 and dist(pp.poses[-1].pose, des.pose) < 1e-4,
          f"first/last pose = current/desired (errors {dist(pp.poses[0].pose, cur.pose):.2e}, {dist(pp.poses[-1].pose, des.pose):.2e} m)")
    stamps = [p.header.stamp.to_sec() for p in pp.poses]
    check(all(b > a for a, b in zip(stamps, stamps[1:])) and all(p.header.frame_id == FRAME for p in pp.poses),
          "pose stamps increase, frames are the base frame")
    steps = [dist(a.pose, b.pose) for a, b in zip(pp.poses, pp.poses[1:])]
    # 0.05 s apart at the Panda's 1.7 m/s Cartesian cap: at most 0.085 m between poses
    check(max(steps) <= 1.7 * 0.05 + 1e-6, f"consecutive poses at most 0.085 m apart (largest {max(steps):.4f} m)")
for label, req, status in (
        ("NaN pose", PosePlanRequest(current=ps(nan, 0, 0.3), desired=des), "invalid_pose"),
        ("zero quaternion", PosePlanRequest(current=cur, desired=ps(0.4, 0.3, 0.25, 0, 0, 0, 0)), "invalid_pose"),
        ("unknown frame", PosePlanRequest(current=cur, desired=ps(0.4, 0.3, 0.25, frame="map")), "invalid_request"),
        ("unreachable desired pose", PosePlanRequest(current=cur, desired=ps(2.0, 0, 0.3)), "unreachable")):
    out = pose_plan(req)
    check(out.status == status and out.reason != "" and not out.poses, f"pose_plan {label}: status {out.status!r}, reason {out.reason!r}")
rostk.finish()
