// `throwkit robot fk URDF --q q1,...,qn [--limits L] [--tool LINK] [--json]`
// Forward kinematics of a robot model: tool-frame position and rotation in the arm base frame,
// plus the flange pose.
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/robot_model.hpp"

namespace throwkit::cli {
namespace {

struct FkOptions {
  std::string urdf, limits, tool, q;
  bool json = false;
};

nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json rot_json(const Eigen::Matrix3d& R) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back({R(r, 0), R(r, 1), R(r, 2)});
  return j;
}

void run_fk(const FkOptions& o) {
  std::string limits = o.limits;
  if (limits.empty()) {
    std::filesystem::path p(o.urdf);
    limits = (p.parent_path() / (p.stem().string() + ".limits.yaml")).string();
    if (!std::filesystem::exists(limits))
      throw Error("--limits not given and the default " + limits +
                  " (the URDF's sibling <stem>.limits.yaml) does not exist; pass --limits FILE");
  }
  const RobotModel model = load_robot_model(o.urdf, limits, o.tool);
  const std::vector<double> qv = parse_list(o.q, "--q");
  if (static_cast<int>(qv.size()) != model.dof())
    throw Error("--q: got " + std::to_string(qv.size()) + " joint values, robot '" + model.name +
                "' has " + std::to_string(model.dof()) + " arm joints (comma-separated, rad)");
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(qv.data(), model.dof());
  check_joint_positions(model, q, "--q");
  RobotWorkspace ws(model);
  const Eigen::Isometry3d tool = forward_kinematics(model, ws, q);
  const Eigen::Isometry3d flange = ws.body_pose.back() * model.flange_offset;

  if (o.json) {
    nlohmann::json j;
    j["schema_version"] = kOutputSchemaVersion;
    j["robot"] = model.name;
    j["base_link"] = model.base_link;
    j["tool_link"] = model.tool_link;
    j["q"] = qv;
    j["position"] = vec_json(tool.translation());
    j["rotation"] = rot_json(tool.linear());
    j["flange"] = {{"position", vec_json(flange.translation())},
                   {"rotation", rot_json(flange.linear())}};
    print_json(rounded(j, 9));  // 1e-9 m / 1e-9: FK is compared against other kinematics
    return;
  }
  auto& os = std::cout;
  os << "robot " << model.name << ", tool frame '" << model.tool_link << "' in base frame '"
     << model.base_link << "'\n";
  os << "position (m): " << fmt_fixed(tool.translation(), 6) << "\n";
  os << "rotation:\n";
  for (int r = 0; r < 3; ++r) os << "  " << fmt_fixed(tool.linear().row(r).transpose().eval(), 6) << "\n";
  os << "flange position (m): " << fmt_fixed(flange.translation(), 6) << "\n";
}

CommandRegistration reg(20, [](CLI::App& app) {
  auto* robot = app.add_subcommand("robot", "Robot model tools (forward kinematics)");
  robot->require_subcommand(1);
  auto opts = std::make_shared<FkOptions>();
  auto* fk = robot->add_subcommand(
      "fk", "Forward kinematics: tool-frame position and rotation in the arm base frame");
  fk->add_option("urdf", opts->urdf, "Robot URDF file")->required()->check(CLI::ExistingFile);
  fk->add_option("--q", opts->q, "Arm joint angles q1,...,qn (rad), comma-separated")
      ->required();
  fk->add_option("--limits", opts->limits,
                 "Limits YAML (default: the URDF's sibling <stem>.limits.yaml)");
  fk->add_option("--tool", opts->tool, "Tool link (default: tool_link of the limits YAML)");
  fk->add_flag("--json", opts->json, "Print JSON with keys position, rotation, flange");
  fk->callback([opts] { run_fk(*opts); });
});

}  // namespace
}  // namespace throwkit::cli
