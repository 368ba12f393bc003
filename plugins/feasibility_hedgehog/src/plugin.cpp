// feasibility/hedgehog: proposes throw candidates by matching the Velocity Hedgehog against the
// BRT (D4.5 sections 2.3.1-2.3.2). Parameters (all optional), under the plugin's `params`:
//
//   samples: 1000000        seed: 1            sigma_min: 0.1        # builder (hedgehog.hpp)
//   z_range: [0, 1.1]       z_step: 0.05       z_bin_halfwidth: -1   # -1: z_step / 2
//   phi_range_deg: [-90, 90]    phi_step_deg: 15
//   gamma_range_deg: [20, 70]   gamma_step_deg: 5
//   cartesian_cap: true     reach_bin: 0.1     threads: 0
//   min_speed_margin: 0.1   max_candidates: 16 gripper_rule: true    palm_z: -0.02   # matcher
//   shoot_tolerance: 1e-6   max_base_travel: 3.0
//
// Thread-safety: after configure(), propose() may be called from several threads at once: the
// hedgehog and the match table are immutable, and each call takes a match workspace from the
// instance's pool (one is allocated per concurrent caller, then reused).
#include <limits>
#include <mutex>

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
    table_ = prepare_match(*hh_, *robot_, mp_, brt_.get());
  }
  const Hedgehog& hedgehog() const { return *hh_; }
  /// The hedgehog as plain data: axes z, phi, gamma; per cell v_max and its fastest configuration.
  std::shared_ptr<const FeasibilityTable> table() const override {
    if (!hh_) return nullptr;
    const HedgehogParams& p = hh_->params();
    auto t = std::make_shared<FeasibilityTable>();
    t->name = "velocity_hedgehog";
    t->axis_names = {"z", "phi", "gamma"};
    t->axes.resize(3);
    for (int i = 0; i < p.nz(); ++i) t->axes[0].push_back(p.z_at(i));
    for (int i = 0; i < p.nphi(); ++i) t->axes[1].push_back(p.phi_at(i));
    for (int i = 0; i < p.ngamma(); ++i) t->axes[2].push_back(p.gamma_at(i));
    t->value_name = "max_speed";
    t->dof = hh_->dof();
    t->value.resize(static_cast<std::size_t>(p.cells()));
    t->q.assign(static_cast<std::size_t>(p.cells()) * t->dof, std::numeric_limits<double>::quiet_NaN());
    for (int c = 0; c < p.cells(); ++c) {  // cell_index is C order over (z, phi, gamma)
      t->value[c] = hh_->v_max(c);
      const auto entries = hh_->cell(c);
      if (entries.empty()) continue;
      const auto q = hh_->q(entries.front());  // fastest first
      for (int k = 0; k < t->dof; ++k) t->q[static_cast<std::size_t>(c) * t->dof + k] = q[k];
    }
    return t;
  }

 private:
  ProposalResult do_propose(const ThrowQuery& query) const override {
    std::unique_ptr<MatchWorkspace> ws = take_workspace();
    ProposalResult r = match(*hh_, *table_, *robot_, *flight_, brt_.get(), mp_, query, alias(), *ws);
    return_workspace(std::move(ws));
    return r;
  }
  std::unique_ptr<MatchWorkspace> take_workspace() const {
    std::lock_guard<std::mutex> lock(pool_mu_);
    if (pool_.empty()) return std::make_unique<MatchWorkspace>();
    std::unique_ptr<MatchWorkspace> ws = std::move(pool_.back());
    pool_.pop_back();
    return ws;
  }
  void return_workspace(std::unique_ptr<MatchWorkspace> ws) const {
    std::lock_guard<std::mutex> lock(pool_mu_);
    pool_.push_back(std::move(ws));
  }
  const RobotModel* robot_ = nullptr;
  std::shared_ptr<const FlightModel> flight_;
  std::shared_ptr<const Brt> brt_;
  std::shared_ptr<const Hedgehog> hh_;
  std::shared_ptr<const MatchTable> table_;
  MatcherParams mp_;
  mutable std::mutex pool_mu_;                                // guards pool_
  mutable std::vector<std::unique_ptr<MatchWorkspace>> pool_;  // idle workspaces
};

}  // namespace throwkit::hedgehog

using throwkit::hedgehog::HedgehogFeasibility;
THROWKIT_REGISTER_PLUGIN(HedgehogFeasibility, throwkit::FeasibilityChecker, "feasibility/hedgehog")
