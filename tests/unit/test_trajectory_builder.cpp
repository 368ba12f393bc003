// TrajectoryBuilder: a built trajectory holds exactly the segments and times given; append_tail
// shifts the tail to the current end; build() refuses (throwkit::Error naming the DoF, the
// segment and the value) non-contiguous or non-finite segments, bad times and DoF counts.
// TrajectoryGenerator::generate refuses a plugin result whose ok and status disagree.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "throwkit/dof.hpp"
#include "throwkit/error.hpp"
#include "throwkit/trajectory.hpp"

using namespace throwkit;

namespace {

/// A two-DoF trajectory: DoF 0 in two segments, DoF 1 in one, both over [0, 1] s.
TrajectoryBuilder two_dofs() {
  TrajectoryBuilder b(2);
  b.append(0, JerkSegment{0.0, 0.4, 1.0, 0.0, 0.0, 3.0});
  b.append(0, JerkSegment{0.4, 0.6, 1.032, 0.24, 1.2, -2.0});
  b.append(1, JerkSegment{0.0, 1.0, -0.5, 0.1, 0.0, 0.0});
  b.set_times(0.7, 1.0);
  return b;
}

/// build() throws an Error containing every needle.
void expect_build_error(TrajectoryBuilder b, const std::vector<std::string>& needles) {
  try {
    (void)b.build();
    ADD_FAILURE() << "built";
  } catch (const Error& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << "lacks '" << n << "': " << e.what();
  }
}

}  // namespace

TEST(TrajectoryBuilder, KeepsSegmentsAndTimes) {
  TrajectoryBuilder b = two_dofs();
  const Trajectory t = b.build();
  EXPECT_EQ(b.dofs(), 0) << "the builder is left empty";
  ASSERT_EQ(t.dofs(), 2);
  EXPECT_EQ(t.target_time(), 0.7);
  EXPECT_EQ(t.duration(), 1.0);
  ASSERT_EQ(t.segments(0).size(), 2u);
  ASSERT_EQ(t.segments(1).size(), 1u);
  const JerkSegment& s = t.segments(0)[1];
  EXPECT_EQ(s.t0, 0.4);
  EXPECT_EQ(s.duration, 0.6);
  EXPECT_EQ(s.p0, 1.032);
  EXPECT_EQ(s.v0, 0.24);
  EXPECT_EQ(s.a0, 1.2);
  EXPECT_EQ(s.j, -2.0);
}

TEST(TrajectoryBuilder, AppendTailShiftsItAndKeepsTheTarget) {
  const Trajectory head = two_dofs().build();
  TrajectoryBuilder tb(2);
  tb.append(0, JerkSegment{0.0, 0.5, 2.0, 0.0, 0.0, 0.0});
  tb.append(1, JerkSegment{0.0, 0.25, -0.4, 0.0, 0.0, 0.0});
  tb.append(1, JerkSegment{0.25, 0.25, -0.4, 0.0, 0.0, 0.0});
  tb.set_times(0.5, 0.5);
  const Trajectory tail = tb.build();
  TrajectoryBuilder b(head);
  b.append_tail(tail);
  EXPECT_EQ(b.duration(), 1.5);
  EXPECT_EQ(b.target_time(), 0.7);
  const Trajectory t = b.build();
  ASSERT_EQ(t.segments(0).size(), 3u);
  ASSERT_EQ(t.segments(1).size(), 3u);
  EXPECT_EQ(t.segments(0)[2].t0, 1.0);
  EXPECT_EQ(t.segments(1)[2].t0, 1.25);
  EXPECT_EQ(t.segments(1)[2].p0, -0.4);
  TrajectoryBuilder wrong(3);
  EXPECT_THROW(wrong.append_tail(tail), Error);
}

TEST(TrajectoryBuilder, ZeroDurationWithoutSegments) {
  TrajectoryBuilder b(3);
  const Trajectory t = b.build();
  EXPECT_EQ(t.dofs(), 3);
  EXPECT_EQ(t.duration(), 0.0);
  TrajectoryBuilder still(2);
  still.append(0, JerkSegment{0, 0, 0.3, 0, 0, 0});
  still.append(1, JerkSegment{0, 0, -0.3, 0, 0, 0});
  EXPECT_EQ(still.build().state_at(0).q[1], -0.3);
}

TEST(TrajectoryBuilder, RefusesBadTrajectories) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrajectoryBuilder(kMaxDofs + 1), Error);
  EXPECT_THROW(TrajectoryBuilder(-1), Error);
  {
    TrajectoryBuilder b(2);
    EXPECT_THROW(b.append(2, JerkSegment{}), Error);
  }
  {  // a gap between the segments of DoF 0
    TrajectoryBuilder b(1);
    b.append(0, JerkSegment{0.0, 0.4, 0, 0, 0, 0});
    b.append(0, JerkSegment{0.5, 0.5, 0, 0, 0, 0});
    b.set_times(1.0, 1.0);
    expect_build_error(std::move(b), {"DoF 0 segment 1", "0.5", "0.4"});
  }
  {  // the first segment not at 0
    TrajectoryBuilder b(1);
    b.append(0, JerkSegment{0.1, 0.9, 0, 0, 0, 0});
    b.set_times(1.0, 1.0);
    expect_build_error(std::move(b), {"DoF 0 segment 0", "0.1"});
  }
  {  // the DoFs end before the duration
    TrajectoryBuilder b = two_dofs();
    b.set_times(0.7, 1.2);
    expect_build_error(std::move(b), {"DoF 0 ends", "1.2"});
  }
  {  // a value that is not finite
    TrajectoryBuilder b(2);
    b.append(0, JerkSegment{0.0, 1.0, 0, 0, 0, 0});
    b.append(1, JerkSegment{0.0, 1.0, 0, nan, 0, 0});
    b.set_times(1.0, 1.0);
    expect_build_error(std::move(b), {"DoF 1 segment 0", "not finite", "nan"});
  }
  {  // a negative segment duration
    TrajectoryBuilder b(1);
    b.append(0, JerkSegment{0.0, -0.1, 0, 0, 0, 0});
    b.set_times(0.0, 0.0);
    expect_build_error(std::move(b), {"DoF 0 segment 0", "negative", "-0.1"});
  }
  {  // target after the end
    TrajectoryBuilder b = two_dofs();
    b.set_times(1.5, 1.0);
    expect_build_error(std::move(b), {"target time", "1.5"});
  }
  {  // a DoF without segments in a trajectory that lasts
    TrajectoryBuilder b(2);
    b.append(0, JerkSegment{0.0, 1.0, 0, 0, 0, 0});
    b.set_times(1.0, 1.0);
    expect_build_error(std::move(b), {"DoF 1", "no segments"});
  }
  {  // a duration that is not finite
    TrajectoryBuilder b(1);
    b.set_times(0.0, std::numeric_limits<double>::infinity());
    expect_build_error(std::move(b), {"duration", "inf"});
  }
}

namespace {
/// A generator that returns whatever result it is given (to test the interface's contract check).
class CannedGenerator : public TrajectoryGenerator {
 public:
  explicit CannedGenerator(TrajectoryResult r) : r_(std::move(r)) {}
  void configure(const PluginContext&, const YamlReader&) override {}
  TrajectoryCapabilities capabilities() const override { return {}; }

 private:
  TrajectoryResult do_generate(const TrajectoryRequest&, const KinematicLimits&) const override { return r_; }
  TrajectoryResult r_;
};

KinematicLimits one_dof_limits() {
  KinematicLimits l;
  l.qd_max = Eigen::VectorXd::Constant(1, 1.0);
  l.qdd_max = Eigen::VectorXd::Constant(1, 2.0);
  l.qddd_max = Eigen::VectorXd::Constant(1, 10.0);
  return l;
}

TrajectoryRequest one_dof_request() {
  TrajectoryRequest q;
  q.start = JointState::zeros(1);
  q.target = JointState::zeros(1);
  q.target.q[0] = 0.5;
  return q;
}
}  // namespace

TEST(TrajectoryGenerator, RefusesResultsWhoseOkAndStatusDisagree) {
  TrajectoryResult consistent;
  consistent.status = TrajectoryStatus::no_profile;
  consistent.failing_dof = 0;
  EXPECT_NO_THROW(CannedGenerator(consistent).generate(one_dof_request(), one_dof_limits()));

  TrajectoryResult ok_without_status;  // a plugin that sets only the old flag
  ok_without_status.ok = true;
  try {
    CannedGenerator(ok_without_status).generate(one_dof_request(), one_dof_limits());
    ADD_FAILURE() << "no error for ok = true with status no_profile";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ok == (status == ok)"), std::string::npos) << e.what();
  }

  TrajectoryResult bad_dof;
  bad_dof.failing_dof = 3;
  try {
    CannedGenerator(bad_dof).generate(one_dof_request(), one_dof_limits());
    ADD_FAILURE() << "no error for failing_dof 3 of 1 DoF";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("failing_dof 3"), std::string::npos) << e.what();
  }
}
