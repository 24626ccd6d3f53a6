#include "scenario/build.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

#include "core/error.hpp"
#include "loader_detail.hpp"
#include "models/transfer_function.hpp"
#include "scenario/flight_mission.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario {
namespace {

Index OutputIndex(const Scenario& s, const std::string& name) {
  for (std::size_t i = 0; i < s.plant.outputs.size(); ++i)
    if (s.plant.outputs[i].name == name) return static_cast<Index>(i);
  throw InvalidArgument("unknown output " + name);
}

models::ContinuousLti FilterModel(const DisturbanceSpec& d) {
  if (!d.has_filter) return models::ContinuousLti(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Ones(1, 1));
  return ToLti(d.filter).model;
}

}  // namespace

namespace {
/// Where disturbance d's filter output f enters a model (A n×n, B n×m, C q×n, D q×m): ẋ += E f,
/// y += F f, with E n×1 and F q×1 (docs/scenario-reference.md, `disturbances[]`):
///   output o:  E = 0,        F = e_o
///   input i:   E = B[:, i],  F = D[:, i]   (u_i as applied to the plant, after the actuators)
///   state j:   E = e_j,      F = 0
/// n may exceed the model's states (filters appended before): E is zero there.
void EntryColumns(const Scenario& s, const DisturbanceSpec& d, const models::ContinuousLti& model, Index n, Matrix& E,
                  Matrix& F) {
  const Index q = model.num_outputs();
  E = Matrix::Zero(n, 1);
  F = Matrix::Zero(q, 1);
  if (!d.output.empty()) {
    F(OutputIndex(s, d.output), 0) = 1.0;
  } else if (!d.input.empty()) {
    const int i = detail::SignalIndex(s.plant.inputs, d.input);
    E.topRows(model.num_states()) = model.B().col(i);
    F = model.D().col(i);
  } else {
    E(detail::SignalIndex(s.plant.states, d.state), 0) = 1.0;
  }
}

/// The model with disturbance d's filter appended as states and one more input:
///   [ẋ; ẋ_f] = [A, E C_f; 0, A_f] [x; x_f] + [B, E D_f; 0, B_f] [u; w],  y = [C, F C_f] [x; x_f] + [D, F D_f] [u; w]
/// (for an output disturbance E = 0: the block-diagonal append with the filter's output summed
/// into y, as the paper's Y_d).
models::ContinuousLti WithDisturbance(const Scenario& s, const DisturbanceSpec& d, const models::ContinuousLti& base,
                                      const models::ContinuousLti& big) {
  const auto f = FilterModel(d);
  const Index n = big.num_states(), nf = f.num_states(), m = big.num_inputs(), q = big.num_outputs();
  Matrix E, F;
  EntryColumns(s, d, base, n, E, F);
  Matrix A = Matrix::Zero(n + nf, n + nf), B = Matrix::Zero(n + nf, m + 1), C(q, n + nf), D(q, m + 1);
  A.topLeftCorner(n, n) = big.A();
  A.topRightCorner(n, nf) = E * f.C();
  A.bottomRightCorner(nf, nf) = f.A();
  B.topLeftCorner(n, m) = big.B();
  B.topRightCorner(n, 1) = E * f.D();
  B.bottomRightCorner(nf, 1) = f.B();
  C << big.C(), F * f.C();
  D << big.D(), F * f.D();
  return models::ContinuousLti(A, B, C, D);
}
}  // namespace

models::ContinuousLti detail::PlacedDisturbanceFilter(const Scenario& s, const DisturbanceSpec& d) {
  // d → y: the filter, then (input, state) the design model's path from where it enters.
  const auto f = FilterModel(d);
  if (!d.output.empty()) {
    const Index ny = static_cast<Index>(s.plant.outputs.size());
    Matrix F = Matrix::Zero(ny, 1);
    F(OutputIndex(s, d.output), 0) = 1.0;
    return models::ContinuousLti(f.A(), f.B(), F * f.C(), F * f.D());
  }
  // The design model with d appended: its last input column is the path d → y.
  const auto model = ToLti(DesignModel(s)).model;
  const auto w = WithDisturbance(s, d, model, model);
  return models::ContinuousLti(w.A(), w.B().rightCols(1), w.C(), w.D().rightCols(1));
}

int detail::SignalIndex(const std::vector<SignalInfo>& signals, const std::string& name) {
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (signals[i].name == name) return static_cast<int>(i);
  throw InvalidArgument("unknown signal " + name);
}

void detail::InputLimitVectors(const Scenario& s, const std::map<std::string, double>& lo,
                               const std::map<std::string, double>& hi, Vector& u_min, Vector& u_max) {
  const Index m = static_cast<Index>(s.plant.inputs.size());
  u_min.resize(m);
  u_max.resize(m);
  for (Index i = 0; i < m; ++i) {
    const auto& name = s.plant.inputs[static_cast<std::size_t>(i)].name;
    u_min(i) = lo.count(name) ? lo.at(name) : -std::numeric_limits<double>::infinity();
    u_max(i) = hi.count(name) ? hi.at(name) : std::numeric_limits<double>::infinity();
  }
}

LtiWithDelays ToLti(const ModelSpec& spec) {
  if (spec.kind == ModelSpec::Kind::kTransferFunction) return {models::ToStateSpace(spec.tf), {spec.tf.dead_time}, {}};
  return {models::ContinuousLti(spec.A, spec.B, spec.C, spec.D), spec.input_delays, {}};
}

LtiWithDelays ToDelayedLti(const ModelSpec& spec) {
  if (!spec.channels) return ToLti(spec);
  return {spec.channels->model, spec.channels->input_delays, spec.channels->input_sources};
}

const ModelSpec& DesignModel(const Scenario& s) { return s.controller_model ? *s.controller_model : s.plant.model; }

sim::PlantModel BuildPlant(const Scenario& s) {
  // Over the input channels where the plant's transfer matrix fans out; an input disturbance enters like
  // its input without the dead times (the folded model, ToLti).
  const auto base = ToDelayedLti(s.plant.model);
  const auto folded = ToLti(s.plant.model).model;
  models::ContinuousLti big = base.model;
  std::vector<double> delays = base.input_delays;
  for (const auto& d : s.disturbances) {
    big = WithDisturbance(s, d, folded, big);  // its filter as extra states, one extra input
    delays.push_back(d.has_filter && d.filter.kind == ModelSpec::Kind::kTransferFunction ? d.filter.tf.dead_time
                     : d.has_filter                                                      ? d.filter.input_delays.front()
                                                                                         : 0.0);
  }
  sim::PlantModel p{big, base.model.num_inputs(), base.model.num_states(), delays, Vector(), s.plant.initial_input,
                    {},  base.input_sources};
  p.initial_state = Vector::Zero(big.num_states());
  p.initial_state.head(s.plant.initial_state.size()) = s.plant.initial_state;
  detail::ApplyActuators(s, p);  // build_mission.cpp
  return p;
}

RunSetup BuildRun(const Scenario& s) {
  RunSetup r;
  std::vector<std::shared_ptr<sim::SampleHook>> controller_hooks;
  try {
    r.plant = BuildPlant(s);
    auto built = std::visit([&](const auto& spec) { return BuildController(spec, s); }, s.controller);
    r.controller = std::move(built.controller);
    r.warnings = std::move(built.warnings);
    controller_hooks = std::move(built.hooks);
    r.names.model_predictions = built.trace_model_prediction;
    r.names.targets = built.trace_target;
  } catch (const InvalidArgument& e) {
    throw ScenarioError(s.source, "controller", std::string("the design failed: ") + e.what());
  } catch (const NumericalError& e) {
    throw ScenarioError(s.source, "controller", std::string("the design failed: ") + e.what());
  }
  for (const auto& o : s.plant.outputs) {
    r.references.push_back(s.references.at(o.name));
    r.names.outputs.push_back(o.name);
  }
  for (const auto& i : s.plant.inputs) r.names.inputs.push_back(i.name);
  for (std::size_t j = 0; j < s.disturbances.size(); ++j) {
    r.disturbances.push_back(s.disturbances[j].signal);
    r.names.disturbances.push_back(s.disturbances[j].name);
    if (s.disturbances[j].measured) r.measured.push_back(static_cast<int>(j));
  }
  r.settings.duration = s.simulation.duration;
  r.settings.sample_period = s.simulation.sample_time;
  r.settings.integrator = s.simulation.integrator;
  r.settings.divergence_bound = s.simulation.divergence_bound;
  for (const auto& x : s.plant.states) r.settings.state_names.push_back(x.name);
  r.settings.dense_subdivisions = s.output.dense_subdivisions;  // indices on the continuous output
  detail::ApplyMission(s, r);  // sensors, seed, trace columns, turbulence: build_mission.cpp
  if (s.flight_mission.enabled) ApplyFlightMission(s, r);                     // build_flight_mission.cpp
  for (auto& h : controller_hooks) r.settings.hooks.push_back(std::move(h));  // after the mission's
  if (s.estimator.enabled) {                                                  // top-level estimator: (build_lq.cpp)
    try {
      r.settings.estimator = BuildEstimator(s);
    } catch (const std::exception& e) {
      throw ScenarioError(s.source, "estimator", std::string("the Kalman filter design failed: ") + e.what());
    }
    for (const auto& x : s.plant.states) r.settings.estimated_states.push_back(x.name);
  }
  detail::ApplyFaults(s, r);  // after the controller and the estimator it reconfigures: build_faults.cpp
  return r;
}

std::string_view ControllerType(const ControllerSpec& spec) {
  return std::visit([](const auto& c) -> std::string_view { return c.kType; }, spec);
}

const SignalLimitsMap& ControllerLimits(const ControllerSpec& spec) {
  static const SignalLimitsMap none;
  const SignalLimitsMap* limits = std::visit([](const auto& c) { return EnforcedLimits(c); }, spec);
  return limits ? *limits : none;
}

namespace {
InputRange FromMaps(const std::map<std::string, double>& lo, const std::map<std::string, double>& hi,
                    const std::string& input) {
  InputRange r;
  if (const auto it = lo.find(input); it != lo.end()) r.min = it->second;
  if (const auto it = hi.find(input); it != hi.end()) r.max = it->second;
  return r;
}
}  // namespace

InputRange CommandLimits(const ControllerSpec& spec, const std::string& input) {
  if (const auto* lq = std::get_if<LqrSpec>(&spec)) return FromMaps(lq->u_min, lq->u_max, input);
  if (const auto* rh = std::get_if<RhlqSpec>(&spec)) return FromMaps(rh->u_min, rh->u_max, input);
  if (const auto* pid = std::get_if<PidSpec>(&spec)) return FromMaps(pid->u_min, pid->u_max, input);
  InputRange r;
  const SignalLimitsMap& limits = ControllerLimits(spec);
  if (const auto it = limits.find(input); it != limits.end()) {
    r.min = it->second.min.front();
    r.max = it->second.max.front();
  }
  return r;
}

control::QpFallback ControllerFallback(const ControllerSpec& spec) {
  return std::visit([](const auto& c) { return FallbackPolicy(c); }, spec);
}

std::vector<std::string> ControllerDesignSummary(const ControllerSpec& spec, const control::Controller& controller) {
  return std::visit([&](const auto& c) { return DesignSummary(c, controller); }, spec);
}

}  // namespace uavmpc::scenario
