// throwkit::Service (the planning server's library part) on configs/panda_ball.yaml: a plan request
// answers what a Planner of its own answers for the same query; malformed requests (bad JSON,
// unknown keys, NaN/huge numbers, wrong sizes, bad ids, too long, too deep) get error objects
// naming the field, and the service keeps answering; replan from a remembered plan starts at the
// state that plan's trajectory has at t; the remembered plans are bounded; shutdown.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/service.hpp"
#include "throwkit/yaml_reader.hpp"

using namespace throwkit;
using nlohmann::json;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

struct Fixture {
  Config config;
  std::shared_ptr<Setup> setup;
  explicit Fixture(const std::string& cfg) : config(load_config(kSrc + "/" + cfg)) {
    setup = make_setup(config, SetupOptions{.progress = false});
  }
};

Fixture& ball() {
  static Fixture f("configs/panda_ball.yaml");
  return f;
}

Service make_service(ServiceOptions o = {}) {
  return Service(ball().setup, load_planner_options(ball().config), std::move(o));
}

// Error code of a response (empty when it is not an error).
std::string code(const json& r) { return r.value("ok", true) ? "" : r.at("error").at("code").get<std::string>(); }
std::string message(const json& r) { return r.at("error").at("message").get<std::string>(); }

TEST(Service, PlanRequestMatchesAPlannerOfItsOwn) {
  Service s = make_service();
  const Eigen::Vector3d target(0.9, 0.3, -0.2);
  json r = s.handle_line(R"({"op": "plan", "id": "a", "target": [0.9, 0.3, -0.2]})");
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  EXPECT_EQ(r.at("id"), "a");
  EXPECT_EQ(r.at("op"), "plan");
  EXPECT_GE(r.at("latency_ms").get<double>(), 0.0);

  Planner own(ball().setup, load_planner_options(ball().config));
  ThrowPlan p = own.plan(own.make_query(target));
  ASSERT_TRUE(p.feasible) << p.reason;  // the config's default target is feasible
  EXPECT_EQ(r.at("status"), std::string(to_string(p.status)));
  EXPECT_EQ(r.at("feasible"), p.feasible);
  EXPECT_NEAR(r.at("plan").at("release").at("time").get<double>(), p.release.time, 1e-6);  // the JSON has 6 decimals
  EXPECT_EQ(r.at("plan").at("candidates").get<int>(), p.candidates);
  EXPECT_TRUE(r.at("plan").contains("trajectory"));

  json lean = s.handle_line(R"({"op": "plan", "id": 2, "target": [0.9, 0.3, -0.2], "samples": false})");
  ASSERT_TRUE(lean.at("ok").get<bool>()) << lean.dump();
  EXPECT_FALSE(lean.at("plan").contains("trajectory"));
  EXPECT_NEAR(lean.at("plan").at("release").at("time").get<double>(), p.release.time, 1e-6);  // the JSON has 6 decimals
}

TEST(Service, PlanFromAGivenStateStartsThere) {
  Service s = make_service();
  Planner own(ball().setup, load_planner_options(ball().config));
  ThrowQuery q = own.make_query(Eigen::Vector3d(1.0, -0.2, -0.1));
  q.current.q[0] += 0.3;
  q.current.qd[1] = 0.2;
  ThrowPlan p = own.plan(q);
  json req = {{"op", "plan"}, {"id", 7}, {"target", {1.0, -0.2, -0.1}},
              {"state", {{"q", std::vector<double>(q.current.q.data(), q.current.q.data() + 7)},
                         {"qd", {0, 0.2, 0, 0, 0, 0, 0}}}}};
  json r = s.handle_line(req.dump());
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  EXPECT_EQ(r.at("status"), std::string(to_string(p.status)));
  if (p.feasible) {
    EXPECT_NEAR(r.at("plan").at("release").at("time").get<double>(), p.release.time, 1e-6);  // the JSON has 6 decimals
    EXPECT_NEAR(r.at("plan").at("trajectory").at("qd")[0][1].get<double>(), 0.2, 1e-6);
  }
}

TEST(Service, MalformedJsonGetsAnErrorAndTheServiceGoesOn) {
  Service s = make_service();
  for (const char* bad : {"{\"op\": \"plan\", \"id\": 1, \"target\": [0.9, 0.3", "not json", "", "{}}",
                          "{\"op\": \"plan\", \"id\": 1, \"target\": [NaN, 0, 0]}"}) {
    json r = s.handle_line(bad);
    EXPECT_EQ(code(r), "parse_error") << bad << " -> " << r.dump();
    EXPECT_TRUE(r.at("id").is_null());
  }
  EXPECT_EQ(code(s.handle_line("[1, 2]")), "parse_error");
  EXPECT_EQ(code(s.handle_line("42")), "parse_error");
  json ok = s.handle_line(R"({"op": "info", "id": 3})");
  EXPECT_TRUE(ok.at("ok").get<bool>()) << ok.dump();
  EXPECT_EQ(ok.at("id"), 3);
}

TEST(Service, UnknownKeysAndOpsAreRefusedByName) {
  Service s = make_service();
  json r = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "tagret": 1})");
  EXPECT_EQ(code(r), "invalid_request");
  EXPECT_NE(message(r).find("tagret"), std::string::npos) << message(r);
  EXPECT_NE(message(r).find("accepted"), std::string::npos) << message(r);
  EXPECT_EQ(r.at("id"), 1);  // the id is echoed even when the request is refused
  r = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "state": {"q": [0,0,0,-1.5,0,1.8,0.8], "v": []}})");
  EXPECT_EQ(code(r), "invalid_request");
  EXPECT_NE(message(r).find("'v'"), std::string::npos) << message(r);
  r = s.handle_line(R"({"op": "plna", "id": 1})");
  EXPECT_EQ(code(r), "unknown_op");
  EXPECT_NE(message(r).find("plna"), std::string::npos);
  EXPECT_EQ(code(s.handle_line(R"({"id": 1})")), "invalid_request");
  EXPECT_EQ(code(s.handle_line(R"({"op": "info"})")), "invalid_request");  // id is required
}

TEST(Service, NonFiniteAndWrongSizesAreRefused) {
  Service s = make_service();
  // 1e400 overflows a double: the JSON parser refuses it, and says why.
  json r = s.handle_line(R"({"op": "plan", "id": 1, "target": [1e400, 0.3, -0.2]})");
  EXPECT_EQ(code(r), "parse_error") << r.dump();
  EXPECT_NE(message(r).find("1e400"), std::string::npos) << message(r);
  // A non-finite value that reaches the service (a json built in code, e.g. by the Python door).
  json inf = {{"op", "plan"}, {"id", 1}, {"target", {0.9, std::numeric_limits<double>::infinity(), -0.2}}};
  r = s.handle(inf);
  EXPECT_EQ(code(r), "invalid_request") << r.dump();
  EXPECT_NE(message(r).find("target[1]"), std::string::npos) << message(r);
  r = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3]})");
  EXPECT_EQ(code(r), "invalid_request");
  EXPECT_NE(message(r).find("target: expected an array of 3 numbers"), std::string::npos) << message(r);
  r = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, "0.3", -0.2]})");
  EXPECT_EQ(code(r), "invalid_request");
  EXPECT_NE(message(r).find("target[1]"), std::string::npos) << message(r);
  r = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "state": {"q": [0, 0, 0]}})");
  EXPECT_EQ(code(r), "invalid_request");
  EXPECT_NE(message(r).find("state.q: expected an array of 7 numbers"), std::string::npos) << message(r);
  EXPECT_NE(message(r).find("panda_joint1"), std::string::npos) << message(r);  // names the joints
  // within the sizes but outside the joint limits: the planner's own error
  r = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "state": {"q": [9, 0, 0, -1.5, 0, 1.8, 0.8]}})");
  EXPECT_EQ(code(r), "invalid_query") << r.dump();
  for (const char* bad_id : {R"({"op": "info", "id": 1.5})", R"({"op": "info", "id": [1]})", R"({"op": "info", "id": null})"})
    EXPECT_EQ(code(s.handle_line(bad_id)), "invalid_request") << bad_id;
  json long_id = {{"op", "info"}, {"id", std::string(300, 'x')}};
  EXPECT_EQ(code(s.handle_line(long_id.dump())), "invalid_request");
}

TEST(Service, InputIsBounded) {
  ServiceOptions o;
  o.max_line_bytes = 1000;
  Service s = make_service(o);
  std::string line = R"({"op": "info", "id": 1, "pad": ")" + std::string(2000, ' ') + "\"}";
  json r = s.handle_line(line);
  EXPECT_EQ(code(r), "line_too_long");
  EXPECT_NE(message(r).find("1000 bytes"), std::string::npos) << message(r);
  std::string deep = R"({"op": "info", "id": 1, "x": )" + std::string(100, '[') + std::string(100, ']') + "}";
  EXPECT_EQ(code(s.handle_line(deep)), "too_deep");
  // brackets inside strings do not count
  json r2 = s.handle_line(R"({"op": "info", "id": "[[[[[[[[[[[[[[[[[[["})");
  EXPECT_TRUE(r2.at("ok").get<bool>()) << r2.dump();
}

TEST(Service, ReplanFromARememberedPlanStartsAtItsStateAtT) {
  Service s = make_service();
  json first = s.handle_line(R"({"op": "plan", "id": "p1", "target": [0.9, 0.3, -0.2]})");
  ASSERT_TRUE(first.at("feasible").get<bool>()) << first.dump();
  // The state the first plan's trajectory has at t, computed independently by a Planner of its own.
  Planner own(ball().setup, load_planner_options(ball().config));
  ThrowPlan p = own.plan(own.make_query(Eigen::Vector3d(0.9, 0.3, -0.2)));
  ASSERT_TRUE(p.feasible);
  const double t = 0.4 * p.release.time;
  const JointState at_t = p.trajectory.state_at(t);

  json req = {{"op", "replan"}, {"id", "p2"}, {"from", {{"plan", "p1"}, {"t", t}}}, {"target", {0.95, 0.35, -0.2}}};
  json r = s.handle_line(req.dump());
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(r.at("start_state").at("q")[i].get<double>(), at_t.q[i], 1e-12);
    EXPECT_NEAR(r.at("start_state").at("qd")[i].get<double>(), at_t.qd[i], 1e-12);
  }
  ThrowQuery q = own.make_query(Eigen::Vector3d(0.95, 0.35, -0.2));
  q.current = at_t;
  ThrowPlan re = own.plan(q);
  EXPECT_EQ(r.at("status"), std::string(to_string(re.status)));
  if (re.feasible) {
    EXPECT_NEAR(r.at("plan").at("release").at("time").get<double>(), re.release.time, 1e-6);  // the JSON has 6 decimals
    // its trajectory starts at that state
    EXPECT_NEAR(r.at("plan").at("trajectory").at("q")[0][2].get<double>(), at_t.q[2], 1e-6);
  }
  // replan without a target keeps the remembered plan's
  json same = s.handle_line(json({{"op", "replan"}, {"id", "p3"}, {"from", {{"plan", "p1"}, {"t", 0.0}}}}).dump());
  ASSERT_TRUE(same.at("ok").get<bool>()) << same.dump();
  EXPECT_EQ(same.at("plan").at("target"), json({0.9, 0.3, -0.2}));
  EXPECT_EQ(same.at("plan").at("release").at("time"), first.at("plan").at("release").at("time"));

  EXPECT_EQ(code(s.handle_line(R"({"op": "replan", "id": 4, "from": {"plan": "nope", "t": 0}})")), "unknown_plan");
  json late = s.handle_line(R"({"op": "replan", "id": 4, "from": {"plan": "p1", "t": 99}})");
  EXPECT_EQ(code(late), "invalid_request");
  EXPECT_NE(message(late).find("from.t"), std::string::npos) << message(late);
  EXPECT_EQ(code(s.handle_line(R"({"op": "replan", "id": 4, "from": {"plan": "p1"}})")), "invalid_request");
  // from a state, the target is required
  EXPECT_EQ(code(s.handle_line(R"({"op": "replan", "id": 4, "from": {"q": [0, 0, 0, -1.5, 0, 1.8, 0.8]}})")),
            "invalid_request");
  json st = s.handle_line(
      R"({"op": "replan", "id": 5, "from": {"q": [0, 0, 0, -1.5, 0, 1.8, 0.8]}, "target": [0.9, 0.3, -0.2]})");
  EXPECT_TRUE(st.at("ok").get<bool>()) << st.dump();
}

TEST(Service, InfeasiblePlansAreAnsweredAndCannotBeReplannedFrom) {
  Service s = make_service();
  json r = s.handle_line(R"({"op": "plan", "id": "far", "target": [6.0, 0.0, -0.2]})");
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  EXPECT_FALSE(r.at("feasible").get<bool>());
  EXPECT_NE(r.at("status"), "ok");
  EXPECT_EQ(code(s.handle_line(R"({"op": "replan", "id": 2, "from": {"plan": "far", "t": 0}})")), "plan_infeasible");
  EXPECT_EQ(code(s.handle_line(R"({"op": "simulate", "id": 3, "plan": "far"})")), "plan_infeasible");
}

TEST(Service, RememberedPlansAreBounded) {
  ServiceOptions o;
  o.max_plans = 2;
  Service s = make_service(o);
  for (int id = 1; id <= 3; ++id)
    ASSERT_TRUE(s.handle_line(json({{"op", "plan"}, {"id", id}, {"target", {0.9, 0.3, -0.2}}, {"samples", false}}).dump())
                    .at("ok")
                    .get<bool>());
  EXPECT_EQ(s.remembered_plans(), 2);
  json gone = s.handle_line(R"({"op": "replan", "id": 9, "from": {"plan": 1, "t": 0}})");
  EXPECT_EQ(code(gone), "unknown_plan");
  EXPECT_NE(message(gone).find("last 2 plans"), std::string::npos) << message(gone);
  EXPECT_TRUE(s.handle_line(R"({"op": "replan", "id": 9, "from": {"plan": 3, "t": 0}, "samples": false})").at("ok").get<bool>());
}

TEST(Service, SimulateWithoutASimulatorSaysSo) {
  ServiceOptions o;
  o.no_simulator_reason = "no simulator plugin loaded";
  Service s = make_service(o);
  ASSERT_EQ(ball().setup->simulator, nullptr);  // panda_ball.yaml names none
  ASSERT_TRUE(s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "samples": false})").at("feasible").get<bool>());
  json r = s.handle_line(R"({"op": "simulate", "id": 2, "plan": 1})");
  EXPECT_EQ(code(r), "no_simulator");
  EXPECT_NE(message(r).find("no simulator plugin loaded"), std::string::npos) << message(r);
  EXPECT_EQ(code(s.handle_line(R"({"op": "simulate", "id": 2, "plan": 1, "perturbation": {"mass": 2}})")), "invalid_request");
}

TEST(Service, SimulateRunsTheRememberedPlanWithItsPerturbation) {
  std::shared_ptr<Simulator> sim;
  try {
    sim = PluginRegistry::instance().create_first<Simulator>();
  } catch (const Error& e) {
    GTEST_SKIP() << "no simulator plugin built: " << e.what();
  }
  sim->configure(ball().setup->ctx, YamlReader(YAML::Node(), ball().config.file, "plugins.simulator.params"));
  ServiceOptions o;
  o.simulator = sim;
  Service s = make_service(o);
  json p = s.handle_line(R"({"op": "plan", "id": 1, "target": [0.9, 0.3, -0.2], "samples": false})");
  ASSERT_TRUE(p.at("feasible").get<bool>()) << p.dump();
  json r = s.handle_line(R"({"op": "simulate", "id": 2, "plan": 1})");
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  EXPECT_EQ(r.at("simulator"), sim->alias());
  // A verified plan, simulated nominally, lands near where the planner predicted (in the box).
  EXPECT_TRUE(r.at("outcome").at("in_box").get<bool>()) << r.dump();
  const json& landing = r.at("outcome").at("landing");
  const json& predicted = p.at("plan").at("predicted_landing");
  EXPECT_NEAR(landing[0].get<double>(), predicted[0].get<double>(), 0.05);
  EXPECT_NEAR(landing[1].get<double>(), predicted[1].get<double>(), 0.05);
  if (sim->capabilities().perturbations) {
    // the true box 1 m away from the planned one: the object misses it
    json miss = s.handle_line(R"({"op": "simulate", "id": 3, "plan": 1, "perturbation": {"box_offset": [1.0, 0, 0]}})");
    ASSERT_TRUE(miss.at("ok").get<bool>()) << miss.dump();
    EXPECT_FALSE(miss.at("outcome").at("in_box").get<bool>()) << miss.dump();
  }
  EXPECT_EQ(code(s.handle_line(R"({"op": "simulate", "id": 4, "plan": 1, "perturbation": {"mass_scale": 0}})")),
            "invalid_request");
}

TEST(Service, InfoDescribesTheSetup) {
  Service s = make_service();
  json r = s.handle_line(R"({"op": "info", "id": "i"})");
  ASSERT_TRUE(r.at("ok").get<bool>()) << r.dump();
  const json& info = r.at("info");
  EXPECT_EQ(info.at("dofs").get<int>(), ball().setup->robot.total_dof());
  EXPECT_EQ(info.at("joint_names").size(), 7u);
  EXPECT_EQ(info.at("joint_names")[0], "panda_joint1");
  EXPECT_EQ(info.at("plugins").at("flight"), "flight/gravity");
  EXPECT_EQ(info.at("versions").at("protocol").get<int>(), kServiceProtocolVersion);
  EXPECT_EQ(info.at("limits").at("max_plans").get<int>(), 64);
}

TEST(Service, ShutdownIsAnsweredAndFlagged) {
  Service s = make_service();
  EXPECT_FALSE(s.shutdown_requested());
  EXPECT_EQ(code(s.handle_line(R"({"op": "shutdown", "id": 1, "now": true})")), "invalid_request");
  EXPECT_FALSE(s.shutdown_requested());
  json r = s.handle_line(R"({"op": "shutdown", "id": 1})");
  EXPECT_TRUE(r.at("ok").get<bool>());
  EXPECT_EQ(r.at("op"), "shutdown");
  EXPECT_TRUE(s.shutdown_requested());
}

TEST(Service, ConstructorRefusesBadOptions) {
  ServiceOptions o;
  o.max_plans = 0;
  EXPECT_THROW(make_service(o), Error);
  EXPECT_THROW(Service(nullptr, PlannerOptions{}), Error);
}

TEST(Service, ReadLineBoundedKeepsMemoryBounded) {
  std::istringstream in("short\r\n" + std::string(10000, 'x') + "\nlast");
  std::string line;
  ASSERT_TRUE(read_line_bounded(in, line, 100));
  EXPECT_EQ(line, "short");
  ASSERT_TRUE(read_line_bounded(in, line, 100));
  EXPECT_EQ(line.size(), 101u);  // the rest of the long line was discarded
  ASSERT_TRUE(read_line_bounded(in, line, 100));
  EXPECT_EQ(line, "last");
  EXPECT_FALSE(read_line_bounded(in, line, 100));
}

}  // namespace
