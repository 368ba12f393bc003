// feasibility/hedgehog: proposes throw candidates by matching the Velocity Hedgehog against the
// BRT (D4.5 sections 2.3.1-2.3.2). Parameters (all optional), under the plugin's `params`:
//
//   samples: 1000000        seed: 1            sigma_min: 0.1        # builder (hedgehog.hpp)
//   z_range: [0, 1.1]       z_step: 0.05       z_bin_halfwidth: -1   # -1: z_step / 2
//   phi_range_deg: [-90, 90]    phi_step_deg: 15
//   gamma_range_deg: [20, 70]   gamma_step_deg: 5
//   cartesian_cap: true     reach_bin: 0.1     threads: 0
//   min_speed_margin: 0.1   max_candidates: 16 gripper_rule: true    palm_z: -0.02   # matcher
//   shoot_tolerance: 1e-6   max_base_travel: 3.0   precompute: true   # false: per-query baseline
//   lazy: true              # false: every table entry looked up exactly, in table order (the
//                           # reference of the lazy best-first form; same candidates)
#include "throwkit/feasibility.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/plugin.hpp"
#include "throwkit/register_plugin.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/matcher.hpp"

namespace throwkit::hedgehog {

class HedgehogFeasibility : public FeasibilityChecker {
 public:
  FeasibilityCapabilities capabilities() const override {
    return {true, false, true};
  }
  void configure(const PluginContext& ctx, const YamlReader& params) override {
    if (!ctx.robot) throw Error("feasibility/hedgehog: needs a robot model in the plugin context");
    if (!ctx.flight)
      throw Error("feasibility/hedgehog (" + ctx.config_file +
                  "): needs the configured flight model (plugins.flight) to close candidates");
    HedgehogParams hp = read_hedgehog_params(params);
    mp_ = read_matcher_params(params);
    params.finish();
    robot_ = ctx.robot;
    flight_ = ctx.flight;
    brt_ = ctx.brt;
    hh_ = build_or_load_hedgehog(*robot_, hp, ctx.cache_dir, ctx.progress);
    // per-entry data and the BRT speed bounds, once
    if (mp_.precompute) table_ = prepare_match(*hh_, *robot_, mp_, brt_.get());
  }
  const Hedgehog& hedgehog() const { return *hh_; }

 private:
  ProposalResult do_propose(const ThrowQuery& query) const override {
    if (!table_) return match_direct(*hh_, *robot_, *flight_, brt_.get(), mp_, query, alias());
    return match(*hh_, *table_, *robot_, *flight_, brt_.get(), mp_, query, alias());
  }
  const RobotModel* robot_ = nullptr;
  std::shared_ptr<const FlightModel> flight_;
  std::shared_ptr<const Brt> brt_;
  std::shared_ptr<const Hedgehog> hh_;
  std::shared_ptr<const MatchTable> table_;
  MatcherParams mp_;
};

}  // namespace throwkit::hedgehog

using throwkit::hedgehog::HedgehogFeasibility;
THROWKIT_REGISTER_PLUGIN(HedgehogFeasibility, throwkit::FeasibilityChecker, "feasibility/hedgehog")
