"""Replanning rate of throwkit_node against a 100 Hz box_pose stream (docs/ros.md).

Run through bench/bench_ros_replan.sh (which starts roscore and the node per configured rate via
tests/ros/run_ros_test.sh); this part streams box poses at 100 Hz for DURATION s, re-arming after
each committed throw, and writes one JSON of figures to $BENCH_OUT:
  - node latency: box_pose receipt to publication of ~trajectory (ReplanStatus.latency_ms), and the
    planner's own time in the same replans (plan_ms, the same-run baseline): median, p99, ratio
  - end-to-end latency: this process publishing the pose to receiving the trajectory
  - achieved rate: replan attempts per armed second, and the median interval between attempts
"""
import json
import math
import os
import statistics
import sys
import threading
import time

import rospy
from geometry_msgs.msg import PoseStamped
from throwkit_ros.msg import ReplanStatus, ThrowCommand
from throwkit_ros.srv import Arm, ArmRequest
from trajectory_msgs.msg import JointTrajectory

sys.path.insert(0, os.path.join(os.environ["THROWKIT_ROOT"], "tests", "ros"))
import rostk  # noqa: E402

DURATION = float(os.environ.get("BENCH_DURATION", "10"))
rospy.init_node("bench_ros_replan", anonymous=True)
rostk.wait_for_node()
rate = rospy.get_param("/throwkit_node/rate")
lock = threading.Lock()
statuses, traj_recv, sent, releases = [], {}, [], {}


def on_status(m):
    with lock:
        statuses.append((time.time(), m))


def on_traj(m):
    with lock:
        traj_recv[m.header.stamp.to_sec()] = time.time()


rospy.Subscriber("/throwkit_node/replan_status", ReplanStatus, on_status, queue_size=10000)
rospy.Subscriber("/throwkit_node/trajectory", JointTrajectory, on_traj, queue_size=10000)


def on_release(m):
    with lock:
        releases[m.plan_id] = m.release_time


rospy.Subscriber("/throwkit_node/release", ThrowCommand, on_release, queue_size=10000)
pub = rospy.Publisher("/box_pose", PoseStamped, queue_size=100, tcp_nodelay=True)
arm = rospy.ServiceProxy("/throwkit_node/arm", Arm)
while pub.get_num_connections() == 0:
    time.sleep(0.05)
time.sleep(0.5)

t0 = time.time()
arm(ArmRequest(arm=True))
armed_since, armed_total, commits_seen = time.time(), 0.0, 0
next_t, k = t0, 0
while time.time() - t0 < DURATION:
    now = time.time()
    p = PoseStamped()
    p.header.stamp = rospy.Time.now()
    p.header.frame_id = "panda_link0"
    p.pose.position.x = 0.9 + 0.05 * math.sin(2 * math.pi * 0.5 * (now - t0))
    p.pose.position.y, p.pose.position.z, p.pose.orientation.w = 0.3, -0.2, 1.0
    pub.publish(p)
    with lock:
        sent.append((now, p.header.stamp.to_sec()))
        n_commit = sum(1 for _, s in statuses if s.status == "committed")
    if n_commit > commits_seen:
        commits_seen = n_commit
        armed_total += time.time() - armed_since
        time.sleep(0.05)
        arm(ArmRequest(arm=True))
        armed_since = time.time()
    k += 1
    next_t = t0 + k * 0.01
    time.sleep(max(0.0, next_t - time.time()))
armed_total += time.time() - armed_since
arm(ArmRequest(arm=False))
time.sleep(0.5)

with lock:
    st = [s for _, s in statuses]
    recv = dict(traj_recv)
    sent_list = list(sent)
attempts = [s for s in st if s.status not in ("committed", "invalid_request")]
pubd = [s for s in attempts if s.published]


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(math.ceil(q * len(v))) - 1)] if v else float("nan")


lat = [s.latency_ms for s in pubd]
plan_ms = [s.plan_ms for s in pubd]
# end to end: sending the box pose a replan answered (ReplanStatus.box_stamp) to receiving its trajectory
sent_at = {stamp: wall for wall, stamp in sent_list}
e2e = []
for s in pubd:
    ts = s.header.stamp.to_sec()
    bs = s.box_stamp.to_sec()
    if ts in recv and bs in sent_at:
        e2e.append(1e3 * (recv[ts] - sent_at[bs]))
ahead = [releases[s.plan_id] for s in pubd if s.plan_id in releases]
a2c, phase_start = [], None
for s in st:
    if s.published and s.elapsed == 0:
        phase_start = s.header.stamp.to_sec()
    if s.status == "committed" and phase_start is not None:
        a2c.append(s.header.stamp.to_sec() - phase_start)
        phase_start = None
gaps = []
for a, b in zip(attempts, attempts[1:]):
    if b.elapsed > 0:  # same armed phase
        gaps.append((b.header.stamp - a.header.stamp).to_sec())
out = {
    "configured_rate_hz": rate,
    "pose_stream_hz": 100,
    "duration_s": DURATION,
    "armed_s": round(armed_total, 3),
    "poses_sent": len(sent_list),
    "replan_attempts": len(attempts),
    "replans_published": len(pubd),
    "throws_committed": commits_seen,
    "achieved_rate_hz": round(len(attempts) / armed_total, 2) if armed_total > 0 else None,
    "median_interval_s": round(statistics.median(gaps), 4) if gaps else None,
    "node_latency_ms": {"median": round(statistics.median(lat), 3), "p99": round(pct(lat, 0.99), 3), "max": round(max(lat), 3)} if lat else None,
    "planner_ms": {"median": round(statistics.median(plan_ms), 3), "p99": round(pct(plan_ms, 0.99), 3)} if plan_ms else None,
    "node_over_planner_median": round(statistics.median(lat) / statistics.median(plan_ms), 3) if lat and plan_ms else None,
    "end_to_end_ms": {"median": round(statistics.median(e2e), 3), "p99": round(pct(e2e, 0.99), 3)} if e2e else None,
    # time from each published replan's start state to its release: how far ahead the throw is
    "release_ahead_s": {"median": round(statistics.median(ahead), 3), "min": round(min(ahead), 3), "max": round(max(ahead), 3)} if ahead else None,
    # first plan of an armed phase to its commit, per committed throw
    "arm_to_commit_s": {"median": round(statistics.median(a2c), 3), "max": round(max(a2c), 3)} if a2c else None,
    "statuses": {k: sum(1 for s in st if s.status == k) for k in sorted(set(s.status for s in st))},
}
print(json.dumps(out, indent=1), flush=True)
with open(os.environ["BENCH_OUT"], "w") as f:
    json.dump(out, f, indent=1)
