// The simulation record's JSON (schema/sim_record.schema.json, docs/output-format.md).
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/plan_json.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/viewer.hpp"

namespace throwkit::viewer {

nlohmann::json sim_record_json(const Setup& s, const ThrowPlan& plan, const SimOutcome& o,
                               const SimPerturbation& p, const std::string& simulator) {
  using nlohmann::json;
  const SimRecording& r = o.recording;
  if (r.t.empty() || r.q.size() != r.t.size() || r.object_position.size() != r.t.size() ||
      r.object_orientation.size() != r.t.size() || r.released.size() != r.t.size())
    throw Error("sim_record_json: the outcome holds no recording (simulate with SimRecordOptions{period > 0})");
  constexpr int kD = kDecimalsSI;
  json q = json::array(), op = json::array(), oq = json::array(), rel = json::array();
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    q.push_back(round_to(r.q[k], kD));
    op.push_back(round_to(r.object_position[k], kD));
    const Eigen::Quaterniond& e = r.object_orientation[k];
    oq.push_back({round_to(e.w(), kD), round_to(e.x(), kD), round_to(e.y(), kD), round_to(e.z(), kD)});
    rel.push_back(r.released[k] != 0);
  }
  std::vector<double> t;
  for (double x : r.t) t.push_back(round_to(x, kD));
  return {{"schema_version", kSimRecordSchemaVersion},
          {"simulator", simulator},
          {"config", s.config.file},
          {"joint_names", joint_names(s.robot)},
          {"period", round_to(r.period, kD)},
          {"t", t},
          {"q", q},
          {"object_position", op},
          {"object_orientation", oq},
          {"released", rel},
          {"release_time", round_to(r.release_time, kD)},
          {"planned_release_time", round_to(plan.release.time, kD)},
          {"box",
           {{"center", round_to(r.box.center, kD)},
            {"size", {round_to(r.box.size.x(), kD), round_to(r.box.size.y(), kD)}},
            {"yaw", round_to(r.box.yaw, kD)},
            {"depth", round_to(r.box_depth, kD)}}},
          {"perturbation",
           {{"release_delay", round_to(p.release_delay, kD)},
            {"box_offset", round_to(p.box_offset, kD)},
            {"mass_scale", round_to(p.mass_scale, kD)},
            {"drag_scale", round_to(p.drag_scale, kD)}}},
          {"outcome",
           {{"ok", o.ok},
            {"in_box", o.in_box},
            {"reason", o.reason},
            {"landing", round_to(o.landing, kD)},
            {"rest", round_to(o.rest, kD)},
            {"landing_error", round_to(o.landing_error, kD)},
            {"max_tracking_error", round_to(o.max_tracking_error, kD)}}}};
}

}  // namespace throwkit::viewer
