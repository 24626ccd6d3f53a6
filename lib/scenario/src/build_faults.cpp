// From the scenario's `faults:` block to the simulator's fault plan (sim/fault.hpp): the faults,
// the reconfigured controller variants and estimators of every detection (designed here, once),
// and the trace's fault_<signal> columns.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario::detail {
namespace {

/// A fault's signal is an input (an actuator fault) or else an output (a sensor fault).
bool IsInput(const Scenario& s, const std::string& name) {
  return std::any_of(s.plant.inputs.begin(), s.plant.inputs.end(), [&](const SignalInfo& i) { return i.name == name; });
}

sim::ActuatorFaultKind ActuatorKind(const std::string& type) {
  if (type == "stuck") return sim::ActuatorFaultKind::kStuck;
  if (type == "hold") return sim::ActuatorFaultKind::kHold;
  if (type == "float") return sim::ActuatorFaultKind::kFloat;
  return sim::ActuatorFaultKind::kEffectiveness;
}

sim::SensorFaultKind SensorKind(const std::string& type) {
  if (type == "dropout") return sim::SensorFaultKind::kDropout;
  if (type == "freeze") return sim::SensorFaultKind::kFreeze;
  return sim::SensorFaultKind::kBias;
}

/// The trace's fault_<signal> columns: 0 before t_f, 1 from the first sample at or after t_f, 2 from
/// its detection (the simulator's rule: the first sample at or after t_f + delay).
class FaultMonitor final : public sim::SampleHook {
 public:
  struct Entry {
    std::string column;
    double time, detection;  ///< t_f; t_f + delay (+inf: not detected)
  };
  explicit FaultMonitor(std::vector<Entry> entries) : entries_(std::move(entries)) {}
  std::vector<std::string> columns() const override {
    std::vector<std::string> c;
    for (const auto& e : entries_) c.push_back(e.column);
    return c;
  }
  void OnSample(Index, double t, const Eigen::Ref<const Vector>&, Eigen::Ref<Matrix>, Eigen::Ref<Vector> out) override {
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const auto& e = entries_[i];
      out(static_cast<Index>(i)) = Reached(t, e.detection) ? 2.0 : Reached(t, e.time) ? 1.0 : 0.0;
    }
  }

 private:
  static bool Reached(double t, double at) {
    return std::isfinite(at) && !(t < at - 1e-12 * std::max(1.0, std::abs(at)));
  }
  std::vector<Entry> entries_;
};

/// The top-level estimator without the outputs in `lost` (their rows of V and their disturbance
/// states dropped); the initial estimate and covariance are left to the hand-over (TakeOver).
std::shared_ptr<estimation::StateEstimator> EstimatorWithout(const Scenario& s, const std::vector<std::string>& lost) {
  Scenario reduced = s;
  auto& e = reduced.estimator;
  std::vector<Index> keep;
  std::vector<std::string> measured;
  for (std::size_t i = 0; i < s.estimator.measured.size(); ++i)
    if (std::find(lost.begin(), lost.end(), s.estimator.measured[i]) == lost.end()) {
      keep.push_back(static_cast<Index>(i));
      measured.push_back(s.estimator.measured[i]);
    }
  if (measured.empty()) throw InvalidArgument("the estimator would have no sensor left");
  e.measured = measured;
  e.measurement_noise = s.estimator.measurement_noise(keep, keep);
  e.initial_estimate = Vector();
  e.initial_covariance = Matrix();
  return BuildEstimator(reduced);
}

}  // namespace

void ApplyFaults(const Scenario& s, RunSetup& r) {
  if (s.mission.faults.empty()) return;
  auto& plan = r.settings.faults;
  const Index nu = static_cast<Index>(s.plant.inputs.size());
  struct Detected {
    double time;
    std::string name;
    bool input;
    Index index;
    double effectiveness;
  };
  std::vector<Detected> detected;
  std::vector<FaultMonitor::Entry> columns;
  for (const auto& [name, f] : s.mission.faults) {
    const bool input = IsInput(s, name);
    const Index index = SignalIndex(input ? s.plant.inputs : s.plant.outputs, name);
    double effectiveness = 0.0;
    if (input) {
      sim::ActuatorFault a{index, ActuatorKind(f.type), f.time,
                           f.type == "stuck"           ? f.position
                           : f.type == "effectiveness" ? f.factor
                                                       : 0.0};
      effectiveness = a.effectiveness();
      plan.actuators.push_back(a);
    } else {
      plan.sensors.push_back({index, SensorKind(f.type), f.time,
                              f.type == "dropout" ? f.reading
                              : f.type == "bias"  ? f.bias
                                                  : 0.0});
    }
    const double detection = f.detected ? f.time + f.detection_delay : std::numeric_limits<double>::infinity();
    if (f.detected) detected.push_back({detection, name, input, index, effectiveness});
    columns.push_back({"fault_" + name, f.time, detection});
  }
  std::stable_sort(detected.begin(), detected.end(),
                   [](const Detected& a, const Detected& b) { return a.time < b.time; });
  Vector gains = Vector::Ones(nu);
  std::vector<std::string> lost;
  bool reconstructs = false;
  for (const auto& d : detected) {
    sim::FaultDetection out;
    out.time = d.time;
    try {
      if (d.input) {  // the MPC's variant for every actuator fault detected so far
        gains(d.index) = d.effectiveness;
        out.controller_variant = r.controller->PrepareReconfiguration(gains);
        if (out.controller_variant < 0) throw InvalidArgument("the controller cannot reconfigure");
        if (r.settings.estimator) out.known_inputs.push_back(d.index);
      } else {  // the estimator on the sensors left, and the output reconstructed from it
        const auto& measured = s.estimator.measured;
        if (std::find(measured.begin(), measured.end(), d.name) != measured.end()) {
          lost.push_back(d.name);
          out.estimator = EstimatorWithout(s, lost);
        }
        out.reconstructed_outputs.push_back(d.index);
        reconstructs = true;
      }
    } catch (const std::exception& e) {
      throw ScenarioError(s.source, "faults." + d.name, std::string("the reconfiguration failed: ") + e.what());
    }
    plan.detections.push_back(std::move(out));
  }
  if (!plan.actuators.empty()) r.names.applied_inputs = true;  // ua_<u>: the surface as it is
  if (!plan.sensors.empty()) r.names.measured_outputs = true;  // ym_<y>: the faulty reading
  if (reconstructs) {
    const auto model = ToLti(DesignModel(s)).model;
    plan.output_C = model.C();
    plan.output_D = model.D().leftCols(nu);
  }
  r.settings.hooks.push_back(std::make_shared<FaultMonitor>(std::move(columns)));
}

}  // namespace uavmpc::scenario::detail

namespace uavmpc::scenario {

std::vector<std::string> FaultSummary(const Scenario& s) {
  std::vector<std::string> lines;
  std::vector<std::string> lost;  // the measured outputs lost so far, in detection order
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [name, f] : s.mission.faults) order.push_back({f.time + f.detection_delay, name});
  std::stable_sort(order.begin(), order.end());
  for (const auto& [when, name] : order) {
    const FaultSpec& f = s.mission.faults.at(name);
    const bool input = detail::IsInput(s, name);
    std::string what = f.type;
    if (f.type == "stuck") what += fmt::format(" at {}", f.position);
    if (f.type == "effectiveness") what += fmt::format(" {}", f.factor);
    if (f.type == "bias") what += fmt::format(" {:+}", f.bias);
    if (f.type == "dropout") what += fmt::format(" (reads {})", f.reading);
    std::string line = fmt::format("fault {}: {} from {} s; ", name, what, f.time);
    if (!f.detected) {
      lines.push_back(line + "not detected (the loop flies it unannounced)");
      continue;
    }
    line += fmt::format("detected at {} s: ", when);
    if (input) {
      line += fmt::format("the MPC switches to its variant designed with {}'s effectiveness {}", name,
                          f.type == "effectiveness" ? f.factor : 0.0);
      if (s.estimator.enabled) line += ", the Kalman filter is fed the surface's position";
    } else {
      const auto& m = s.estimator.measured;
      if (std::find(m.begin(), m.end(), name) != m.end()) lost.push_back(name);
      std::string left;
      for (const auto& o : m)
        if (std::find(lost.begin(), lost.end(), o) == lost.end()) left += (left.empty() ? "" : ", ") + o;
      line += fmt::format("the Kalman filter continues on {}; the controller receives its estimate of {}", left, name);
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace uavmpc::scenario
