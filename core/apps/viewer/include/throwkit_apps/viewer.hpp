#pragma once
// The viewer: `throwkit view`'s page. From a plan JSON (docs/output-format.md, "Plan JSON") and
// optionally a simulation record (docs/output-format.md, "Simulation record"), builds the scene
// (link poses by forward kinematics of the robot model at every sample, the mounting surface, the
// target box, the tool path, the predicted flight, the release point and the landing points of
// releases across the delay window) and writes one self-contained HTML page: the vendored
// three.js bundle (third_party/three, pinned version) and the page script inlined, no network.
// docs/viewer.md describes the page. Also the simulation record's JSON writer.
//
// Thread-safety: free functions on const inputs; safe to call concurrently.
#include <nlohmann/json.hpp>
#include <string>

#include "throwkit/plan.hpp"
#include "throwkit/simulator.hpp"

namespace throwkit {
struct Setup;
}

namespace throwkit::viewer {

/// schema_version of the simulation record (schema/sim_record.schema.json).
inline constexpr const char* kSimRecordSchemaVersion = "1.0";

struct ViewOptions {
  double sample_step = 0.01;  ///< s, the page's animation samples (plan and simulation)
  int spread_samples = 15;    ///< releases sampled across the delay window (>= 2)
  std::string title;          ///< page title; empty: "throwkit: <config file name>"
};

/// The scene the page draws (its JSON layout is the page script's input; see viewer.cpp).
/// `plan` must be a feasible plan JSON of `setup`'s robot (its joint_names); `sim` may be null.
/// Throws throwkit::Error naming the key when the plan or the record is malformed, infeasible, or
/// made for another robot.
nlohmann::json scene_json(const Setup& setup, const nlohmann::json& plan, const nlohmann::json* sim,
                          const ViewOptions& opt = {});

/// The HTML page of a scene: three.js, the page script and the scene inlined.
std::string page_html(const nlohmann::json& scene);

/// scene_json + page_html, written to `file` atomically (tmp + rename). Throws throwkit::Error.
void write_view(const Setup& setup, const nlohmann::json& plan, const nlohmann::json* sim,
                const std::string& file, const ViewOptions& opt = {});

/// The simulation record of one run (schema/sim_record.schema.json): `outcome.recording` (must be
/// non-empty), the run's outcome and perturbation, the simulator alias, the plan's joint names.
nlohmann::json sim_record_json(const Setup& setup, const ThrowPlan& plan, const SimOutcome& outcome,
                               const SimPerturbation& perturbation, const std::string& simulator);

/// Reads a JSON file (bounded size) naming `what` ("plan", "simulation record") in errors.
nlohmann::json read_json_file(const std::string& file, const std::string& what);

/// Writes text to `file` atomically (tmp + rename); throws throwkit::Error naming the file.
void write_text_file(const std::string& file, const std::string& text);

}  // namespace throwkit::viewer
