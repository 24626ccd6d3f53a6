// No heap allocation in any controller's Step() after the first sample, nor in any Kalman filter
// Update(): the README's claim, proven for every configuration in configs/ (dmc, laguerre, mpc, lqr,
// rhlq, pid) as written (constrained) and with its controller's constraints removed
// (unconstrained), in the closed loop of sim::Simulate (after a detected fault too, in the MPC's
// reconfigured variant), with the counter of
// tests/support/allocation_counter.hpp (operator new and malloc: Eigen allocates with malloc).
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "allocation_counter.hpp"
#include "control/dmc/dmc_controller.hpp"
#include "estimation/kalman_filter.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "sim/simulator.hpp"

using namespace uavmpc;
using uavmpc::testing::AllocationCounter;

namespace {

/// Forwards to the controller under test and counts the allocations of its Step() and, on the same
/// measurement and previous input, of the Update() of Kalman filters built from the scenario's
/// estimator settings (steady-state gain, time-varying covariance, with output-disturbance states).
class CountingController final : public control::Controller {
 public:
  CountingController(control::Controller& inner, std::vector<estimation::KalmanFilter> filters)
      : inner_(inner), filters_(std::move(filters)), u_prev_(Vector::Zero(inner.num_inputs())) {}

  double sample_period() const override { return inner_.sample_period(); }
  Index num_inputs() const override { return inner_.num_inputs(); }
  Index num_outputs() const override { return inner_.num_outputs(); }
  int preview_length() const override { return inner_.preview_length(); }
  bool wants_plant_state() const override { return inner_.wants_plant_state(); }
  void ObservePlantState(const Eigen::Ref<const Vector>& x) override { inner_.ObservePlantState(x); }
  const control::StepInfo& last_step() const override { return inner_.last_step(); }
  void Reconfigure(int index) override { inner_.Reconfigure(index); }  // a detected fault (faults:)

  const Vector& Step(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Matrix>& r,
                     const Eigen::Ref<const Vector>& d) override {
    AllocationCounter counter;
    const Vector& u = inner_.Step(y, r, d);
    const long step = counter.count();
    for (auto& f : filters_) f.Update(y, u_prev_);
    const long total = counter.Stop();
    if (samples_ > 0) {  // the first sample is the warm-up
      step_allocations_ += step;
      update_allocations_ += total - step;
    }
    ++samples_;
    qp_samples_ += inner_.last_step().status != control::StepStatus::kUnconstrained;
    u_prev_ = u;
    return u;
  }

  long step_allocations() const { return step_allocations_; }
  long update_allocations() const { return update_allocations_; }
  long samples() const { return samples_; }
  long qp_samples() const { return qp_samples_; }
  std::size_t num_filters() const { return filters_.size(); }

 private:
  control::Controller& inner_;
  std::vector<estimation::KalmanFilter> filters_;
  Vector u_prev_;
  long samples_ = 0, step_allocations_ = 0, update_allocations_ = 0, qp_samples_ = 0;
};

/// The Kalman filter variants of a scenario's estimator (none without one).
std::vector<estimation::KalmanFilter> FilterVariants(const std::shared_ptr<estimation::KalmanFilter>& kf) {
  std::vector<estimation::KalmanFilter> out;
  if (!kf) return out;
  out.reserve(4);
  estimation::KalmanSettings s = kf->settings();
  s.output_disturbance = false;
  s.initial_estimate.resize(0);
  s.initial_covariance.resize(0, 0);
  for (bool tv : {false, true}) {
    s.time_varying = tv;
    out.emplace_back(s);
  }
  const auto p = static_cast<Index>(s.measured.size());
  s.output_disturbance = true;
  s.disturbance_noise = 1e-6 * Matrix::Identity(p, p);
  for (bool tv : {false, true}) {
    s.time_varying = tv;
    out.emplace_back(s);
  }
  return out;
}

}  // namespace

/// Whether the built controller enforces limits: the QP's constraints (dmc, laguerre, mpc) or the
/// input saturation (lqr, rhlq, pid).
bool HasLimits(const control::Controller& c) {
  auto finite = [](const Vector& v) { return v.size() > 0 && v.array().isFinite().any(); };
  if (const auto* d = dynamic_cast<const control::DmcController*>(&c)) return d->design().has_constraints;
  if (const auto* m = dynamic_cast<const control::DiscreteMpcController*>(&c)) return m->has_constraints();
  if (const auto* l = dynamic_cast<const control::LaguerreController*>(&c)) return l->has_constraints();
  if (const auto* q = dynamic_cast<const control::LqController*>(&c))
    return finite(q->settings().u_min) || finite(q->settings().u_max);
  if (const auto* p = dynamic_cast<const control::PidController*>(&c))
    return finite(p->settings().u_min) || finite(p->settings().u_max);
  FAIL("unknown controller class");
  return false;
}

TEST_CASE("control: no allocation in any Step() or Kalman Update() after the first sample", "[alloc][control]") {
  std::vector<std::string> configs;
  for (const auto& e : std::filesystem::directory_iterator(std::string(UAVMPC_SOURCE_DIR) + "/configs"))
    // The flight-path missions need the flight plant and their guidance hooks (RunSetup::flight),
    // which this test's plain LTI Simulate does not wire; their controllers are the LQR of
    // trainer60_bank_lqr, covered here.
    if (e.path().extension() == ".yaml" && e.path().filename().string().rfind("mission_", 0) != 0)
      configs.push_back(e.path().string());
  std::sort(configs.begin(), configs.end());
  REQUIRE(configs.size() >= 30);
  std::set<std::string> covered;  // "<type> with limits" / "<type> without limits"
  long filtered_runs = 0;
  for (const auto& path : configs) {
    bool had_limits = false;
    for (bool strip : {false, true}) {
      if (strip && !had_limits) break;
      // At most 3 s of each run: every configuration's reference steps (and its limits act) by then;
      // 4.5 s with faults, so that the MPC's reconfigured variant (detected at 3.1 s) runs too; at
      // least 30 samples (wood_berry_dmc samples once a minute, its unit of time).
      const auto as_written = scenario::LoadScenarioFile(path);
      const bool faults = !as_written.mission.faults.empty();
      const double duration = std::max(faults ? 4.5 : 3.0, 30 * as_written.simulation.sample_time);
      std::vector<std::string> overrides = {"simulation.duration=" + std::to_string(duration)};
      if (strip) overrides.push_back("controller.constraints={}");
      const auto s = scenario::LoadScenarioFile(path, overrides);
      auto setup = scenario::BuildRun(s);
      const bool limits = HasLimits(*setup.controller);
      had_limits = limits;
      if (strip && limits) break;  // limits that are not under controller.constraints
      CountingController counting(
          *setup.controller,
          FilterVariants(std::dynamic_pointer_cast<estimation::KalmanFilter>(setup.settings.estimator)));
      const auto run = sim::Simulate(setup.plant, counting, setup.references, setup.disturbances, setup.measured,
                                     setup.names, setup.settings);
      if (faults) {  // the run reached the detection (fault_<signal> = 2 at the end)
        const auto& tr = run.trace;
        bool detected = false;
        for (std::size_t c = 0; c < tr.columns().size(); ++c)
          if (tr.columns()[c].rfind("fault_", 0) == 0)
            detected = detected || tr.at(tr.num_rows() - 1, static_cast<Index>(c)) == 2.0;
        CHECK(detected);
      }
      const std::string type(scenario::ControllerType(s.controller));
      INFO(path << (strip ? " without its constraints" : "") << ": " << type << ", " << counting.samples()
                << " samples, " << counting.qp_samples() << " with a QP");
      CHECK(counting.samples() >= 30);
      CHECK(counting.step_allocations() == 0);
      CHECK(counting.update_allocations() == 0);
      if (limits && (type == "dmc" || type == "mpc" || type == "laguerre")) CHECK(counting.qp_samples() > 0);
      covered.insert(type + (limits ? " with limits" : " without limits"));
      filtered_runs += counting.num_filters() > 0;
    }
  }
  const std::set<std::string> expected = {"dmc with limits",         "dmc without limits", "laguerre with limits",
                                          "laguerre without limits", "mpc with limits",    "mpc without limits",
                                          "lqr with limits",         "lqr without limits", "rhlq with limits",
                                          "rhlq without limits",     "pid with limits",    "pid without limits"};
  for (const auto& e : expected) {
    INFO(e);
    CHECK(covered.count(e) == 1);
  }
  CHECK(filtered_runs >= 4);  // the Kalman variants ran in the loops of the configurations with an estimator
}

TEST_CASE("control: no allocation in a DMC Step() with the settled horizon folded", "[alloc][control]") {
  // No shipped configuration reaches past N + M, so the folded path (DmcSettledFold) is run here:
  // stable, with the disturbance-lag tail (two rows), and integrating (two cost columns).
  const std::string path = std::string(UAVMPC_SOURCE_DIR) + "/configs/paper_fig4_output_limit.yaml";
  const std::vector<std::string> common = {"simulation.duration=3", "controller.prediction_horizon=200",
                                           "controller.control_horizon=10"};
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {},
           {"controller.estimator.noise_filter_time_constant=0.2", "controller.estimator.disturbance_time_constant=3"},
           {"controller.integrating_outputs=[p]"}}) {
    auto overrides = common;
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    const auto s = scenario::LoadScenarioFile(path, overrides);
    auto setup = scenario::BuildRun(s);
    const auto& dmc = dynamic_cast<const control::DmcController&>(*setup.controller);
    REQUIRE(dmc.design().folded());
    CountingController counting(*setup.controller, {});
    sim::Simulate(setup.plant, counting, setup.references, setup.disturbances, setup.measured, setup.names,
                  setup.settings);
    INFO(fmt::format("{}: {} samples, {} with a QP", fmt::join(overrides, " "), counting.samples(),
                     counting.qp_samples()));
    CHECK(counting.samples() >= 30);
    CHECK(counting.qp_samples() > 0);
    CHECK(counting.step_allocations() == 0);
  }
}
