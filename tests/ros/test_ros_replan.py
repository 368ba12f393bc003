"""The box_pose replanning loop against a 100 Hz pose stream (run by run_ros_test.sh with
configs/panda_ball.yaml, _rate:=20 _commit_time:=0.1): replans at about ~rate (slots 1/rate
apart, never closer than a quarter period), each trajectory within the limits and starting at the state the previous one
commands at that instant, no replan after the commit time, bad poses answered with a status."""
import bisect
import math
import statistics
import threading
import time

import rospy
from geometry_msgs.msg import PoseStamped
from throwkit_ros.msg import ReplanStatus, ThrowCommand
from throwkit_ros.srv import Arm, ArmRequest
from trajectory_msgs.msg import JointTrajectory

import rostk
from rostk import check

rospy.init_node("test_ros_replan", anonymous=True)
rostk.wait_for_node()
RATE = rospy.get_param("/throwkit_node/rate")
COMMIT = rospy.get_param("/throwkit_node/commit_time")
lim = rostk.robot_limits()
lock = threading.Lock()
statuses, trajs, releases = [], {}, {}


def on_status(m):
    with lock:
        statuses.append((time.time(), m))


def on_traj(m):
    with lock:
        trajs[m.header.stamp.to_sec()] = m


def on_release(m):
    with lock:
        releases[m.plan_id] = m


rospy.Subscriber("/throwkit_node/replan_status", ReplanStatus, on_status, queue_size=1000)
rospy.Subscriber("/throwkit_node/trajectory", JointTrajectory, on_traj, queue_size=1000)
rospy.Subscriber("/throwkit_node/release", ThrowCommand, on_release, queue_size=1000)
pub = rospy.Publisher("/box_pose", PoseStamped, queue_size=100, tcp_nodelay=True)
arm = rospy.ServiceProxy("/throwkit_node/arm", Arm)
for _ in range(50):  # connections up
    if pub.get_num_connections() > 0:
        break
    time.sleep(0.05)
time.sleep(0.3)


def box(t, bad=False):
    p = PoseStamped()
    p.header.stamp = rospy.Time.now()
    p.header.frame_id = "panda_link0"
    p.pose.position.x = 0.9 + 0.05 * math.sin(2 * math.pi * 0.5 * t)
    p.pose.position.y = 0.3
    p.pose.position.z = -0.2 if not bad else float("nan")
    p.pose.orientation.w = 1.0
    return p


# --- a bad pose while armed: a status, no trajectory, the loop goes on
check(arm(ArmRequest(arm=True)).ok, "arm")
pub.publish(box(0, bad=True))
time.sleep(0.3)
with lock:
    first = list(statuses)
check(len(first) == 1 and first[0][1].status == "invalid_request" and "finite" in first[0][1].reason and not first[0][1].published,
      f"a NaN box pose gets status invalid_request: {[(s.status, s.reason) for _, s in first]}")
with lock:
    statuses.clear()
    trajs.clear()

# --- 100 Hz for 4 s, re-arming after each committed throw
T, t0 = 4.0, time.time()
arm(ArmRequest(arm=True))
phases = [time.time()]
next_t, last_commit_seen = t0, 0
while time.time() - t0 < T:
    pub.publish(box(time.time() - t0))
    with lock:
        n_commit = sum(1 for _, s in statuses if s.status == "committed")
    if n_commit > last_commit_seen:  # the throw runs as planned; start the next one a bit later
        last_commit_seen = n_commit
        time.sleep(0.05)
        arm(ArmRequest(arm=True))
        phases.append(time.time())
    next_t += 0.01
    time.sleep(max(0.0, next_t - time.time()))
arm(ArmRequest(arm=False))
time.sleep(0.3)

with lock:
    st = [s for _, s in statuses]
    tr = dict(trajs)
    rel = dict(releases)
attempts = [s for s in st if s.status != "committed"]
ok = [s for s in attempts if s.published]
check(len(ok) >= 10, f"{len(ok)} replans published of {len(attempts)} attempts ({len(st) - len(attempts)} commits)")
# A replan from a moving state may be infeasible (e.g. joint 1 too close to its limit at that
# speed): it must say why in the planner's terms, publish nothing, and leave the current
# trajectory running (the continuity check below samples the last published one).
PLAN_STATUSES = {"ok", "no_candidate", "none_landing", "none_within_limits", "none_collision_free",
                 "budget_exhausted", "command_before_start", "invalid_query"}
bad_status = [(s.status, s.reason[:80]) for s in attempts if s.status not in PLAN_STATUSES or
              (s.status == "ok") != s.published or (s.status != "ok" and not s.reason)]
check(not bad_status, f"every attempt has a planner status, a reason when infeasible, a trajectory when ok: {bad_status[:3]}")
n_inf = sum(1 for s in attempts if s.status != "ok")
print(f"{n_inf} of {len(attempts)} replans infeasible: {sorted(set(s.status for s in attempts if s.status != 'ok'))}", flush=True)
check(len(ok) >= 0.5 * len(attempts), f"most replans feasible ({len(ok)} of {len(attempts)})")

# rate: consecutive attempts of one armed phase at least 1/rate apart (the limiter), and about 1/rate
gaps = []
prev = None
for s in st:
    if s.status == "committed" or (prev is not None and prev.status == "committed"):
        prev = s
        continue
    if prev is not None and prev.status != "committed" and s.elapsed > 0:
        gaps.append((s.header.stamp - prev.header.stamp).to_sec())
    prev = s
if gaps:
    med = statistics.median(gaps)
    check(min(gaps) >= 0.25 / RATE - 1e-3, f"no two replans closer than a quarter period 0.25/rate = {0.25 / RATE:.4f} s (closest {min(gaps):.4f} s)")
    n_armed = sum(gaps)
    check(len(gaps) <= n_armed * RATE + 1, f"at most rate x time replans: {len(gaps)} intervals in {n_armed:.3f} s at {RATE} Hz")
    check(med <= 1 / RATE + 0.015, f"median replan interval {med:.4f} s ~ 1/rate (achieved {1 / med:.1f} Hz; configured {RATE} Hz, poses at 100 Hz)")
lat = sorted(s.latency_ms for s in ok)
print(f"replan latency median {statistics.median(lat):.3f} ms, max {lat[-1]:.3f} ms over {len(lat)} replans", flush=True)

# each trajectory within limits and continuous with the one before it
def state_at(m, t):
    ts = [p.time_from_start.to_sec() for p in m.points]
    k = min(max(bisect.bisect_right(ts, t) - 1, 0), len(ts) - 2)
    a, b = m.points[k], m.points[k + 1]
    w = (t - ts[k]) / (ts[k + 1] - ts[k])
    return [x + w * (y - x) for x, y in zip(a.positions, b.positions)]


worst_jump, worst_limit = 0.0, ""
prev_traj = None
for s in st:
    if not s.published:
        if s.status == "committed":
            prev_traj = None
        continue
    m = tr.get(s.header.stamp.to_sec())
    if m is None:
        check(False, f"trajectory of plan {s.plan_id} received")
        continue
    why = rostk.trajectory_within_limits(m, lim)
    if why and not worst_limit:
        worst_limit = f"plan {s.plan_id}: {why}"
    if prev_traj is not None and s.elapsed > 0:
        q_prev = state_at(prev_traj, s.elapsed)
        worst_jump = max(worst_jump, max(abs(a - b) for a, b in zip(q_prev, m.points[0].positions)))
    r = rel.get(s.plan_id)
    if r is None or r.header.stamp != m.header.stamp:
        check(False, f"release command of plan {s.plan_id} published with the trajectory's stamp")
    prev_traj = m
check(worst_limit == "", f"every replanned trajectory within the limits {worst_limit}")
check(worst_jump < 2e-3, f"each replan starts at the state the previous trajectory commands then (largest joint gap {worst_jump:.2e} rad)")

# commit: nothing published after a commit within its phase, and the commit came before release - commit_time
for i, s in enumerate(st):
    if s.status != "committed":
        continue
    last = next((x for x in reversed(st[:i]) if x.published), None)
    if last is None:
        continue
    r = rel[last.plan_id]
    check(s.elapsed >= min(r.command_time, r.release_time - COMMIT) - 1e-6 and s.elapsed <= r.release_time,
          f"commit of plan {last.plan_id} at {s.elapsed:.3f} s: after min(command {r.command_time:.3f}, release {r.release_time:.3f} - {COMMIT}) and before release")
check(sum(1 for s in st if s.status == "committed") >= 1, "at least one throw committed")
rostk.finish()
