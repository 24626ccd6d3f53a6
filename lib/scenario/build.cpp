#include "scenario/build.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "models/transfer_function.hpp"
#include "scenario/loader.hpp"
#include "scenario/loader_detail.hpp"

namespace uavmpc::scenario {
namespace {

Index OutputIndex(const Scenario& s, const std::string& name) {
  for (std::size_t i = 0; i < s.plant.outputs.size(); ++i)
    if (s.plant.outputs[i].name == name) return static_cast<Index>(i);
  throw InvalidArgument("unknown output " + name);
}

/// Per-signal horizon values → rows × signals matrix (the last value of each list repeats).
template <typename Get>
Matrix HorizonMatrix(const std::vector<SignalInfo>& signals, Get get) {
  std::size_t rows = 1;
  for (const auto& sig : signals) rows = std::max(rows, get(sig.name).size());
  Matrix m(static_cast<Index>(rows), static_cast<Index>(signals.size()));
  for (std::size_t c = 0; c < signals.size(); ++c) {
    const auto& v = get(signals[c].name);
    for (std::size_t r = 0; r < rows; ++r)
      m(static_cast<Index>(r), static_cast<Index>(c)) = v[std::min(r, v.size() - 1)];
  }
  return m;
}

models::ContinuousLti FilterModel(const DisturbanceSpec& d) {
  if (!d.has_filter) return models::ContinuousLti(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Ones(1, 1));
  return ToLti(d.filter).model;
}

/// The filter of disturbance d as an ny-output model (its output placed at the output it enters).
models::ContinuousLti PlacedFilter(const Scenario& s, const DisturbanceSpec& d) {
  const auto f = FilterModel(d);
  const Index ny = static_cast<Index>(s.plant.outputs.size());
  Matrix E = Matrix::Zero(ny, 1);
  E(OutputIndex(s, d.output), 0) = 1.0;
  return models::ContinuousLti(f.A(), f.B(), E * f.C(), E * f.D());
}

}  // namespace

LtiWithDelays ToLti(const ModelSpec& spec) {
  if (spec.kind == ModelSpec::Kind::kTransferFunction) return {models::ToStateSpace(spec.tf), {spec.tf.dead_time}};
  return {models::ContinuousLti(spec.A, spec.B, spec.C, spec.D), spec.input_delays};
}

sim::PlantModel BuildPlant(const Scenario& s) {
  const auto base = ToLti(s.plant.model);
  models::ContinuousLti big = base.model;
  std::vector<double> delays = base.input_delays;
  for (const auto& d : s.disturbances) {
    const auto placed = PlacedFilter(s, d);
    // Append the filter as extra states and one extra input; its output adds to y.
    const auto appended = models::Append(big, placed);
    const Index ny = big.num_outputs();
    Matrix T(ny, 2 * ny);
    T << Matrix::Identity(ny, ny), Matrix::Identity(ny, ny);
    big = models::ContinuousLti(appended.A(), appended.B(), T * appended.C(), T * appended.D());
    delays.push_back(d.has_filter && d.filter.kind == ModelSpec::Kind::kTransferFunction ? d.filter.tf.dead_time
                     : d.has_filter                                                      ? d.filter.input_delays.front()
                                                                                         : 0.0);
  }
  sim::PlantModel p{
      big, static_cast<Index>(s.plant.inputs.size()), base.model.num_states(), delays, Vector(), s.plant.initial_input,
      {}};
  p.initial_state = Vector::Zero(big.num_states());
  p.initial_state.head(s.plant.initial_state.size()) = s.plant.initial_state;
  detail::ApplyActuators(s, p);  // build_mission.cpp
  return p;
}

control::DmcModel BuildDmcModel(const Scenario& s) {
  const auto& d = s.controller.dmc;
  const auto lti = ToLti(d.model ? *d.model : s.plant.model);
  control::DmcModel m{lti.model, lti.input_delays, {}};
  for (const auto& dist : s.disturbances)
    if (dist.measured) m.measured.push_back(PlacedFilter(s, dist));
  return m;
}

control::DmcSettings BuildDmcSettings(const Scenario& s) {
  const auto& d = s.controller.dmc;
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  control::DmcSettings c;
  c.sample_period = s.simulation.sample_time;
  c.model_horizon = d.model_horizon;
  c.prediction_horizon = d.prediction_horizon;
  c.move_blocks = d.control_horizon.size() == 1
                      ? control::BlocksFromControlHorizon(d.control_horizon[0], d.prediction_horizon)
                      : d.control_horizon;
  c.output_weight =
      HorizonMatrix(outs, [&](const std::string& n) -> const HorizonValues& { return d.output_weight.at(n); });
  c.move_weight = HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.move_weight.at(n); });
  c.u_min = HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).min; });
  c.u_max = HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).max; });
  c.du_max =
      HorizonMatrix(ins, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).move_max; });
  c.y_min = HorizonMatrix(outs, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).min; });
  c.y_max = HorizonMatrix(outs, [&](const std::string& n) -> const HorizonValues& { return d.constraints.at(n).max; });
  c.soft_output_limits = d.soft_output_limits;
  c.soft_linear_penalty = d.soft_penalty;
  c.soft_quadratic_penalty = d.soft_quadratic_penalty;
  const Index ny = static_cast<Index>(outs.size());
  c.noise_filter_time_constant.resize(ny);
  c.disturbance_time_constant.resize(ny);
  c.integrating_outputs.assign(static_cast<std::size_t>(ny), false);
  for (Index o = 0; o < ny; ++o) {
    const auto& name = outs[static_cast<std::size_t>(o)].name;
    c.noise_filter_time_constant(o) = d.noise_filter_time_constant.at(name);
    c.disturbance_time_constant(o) = d.disturbance_time_constant.at(name);
    c.integrating_outputs[static_cast<std::size_t>(o)] =
        std::find(d.integrating_outputs.begin(), d.integrating_outputs.end(), name) != d.integrating_outputs.end();
  }
  c.preview = d.preview;
  c.initial_input = s.plant.initial_input;
  const auto plant = ToLti(s.plant.model).model;
  c.initial_output = plant.C() * s.plant.initial_state + plant.D() * s.plant.initial_input;
  c.qp.max_iterations = d.qp_max_iterations;
  c.qp.primal_tolerance = d.qp_tolerance;
  c.fallback = d.fallback;
  return c;
}

control::LaguerreSettings BuildLaguerreSettings(const Scenario& s) {
  const auto& l = s.controller.laguerre;
  const auto& ins = s.plant.inputs;
  const auto& outs = s.plant.outputs;
  const Index m = static_cast<Index>(ins.size()), q = static_cast<Index>(outs.size());
  control::LaguerreSettings c;
  c.sample_period = s.simulation.sample_time;
  const auto plant = ToLti(s.plant.model).model;
  const Index nm = plant.num_states(), n = nm + q;
  for (const auto& i : ins) {
    c.design.poles.push_back(l.pole.at(i.name));
    c.design.terms.push_back(l.terms.at(i.name));
  }
  c.design.horizon = l.horizon;
  if (l.state_weight.size()) {
    c.design.Q = l.state_weight;
  } else {  // Q = Cᵀ diag(Q_y) C with C = [0 I]
    c.design.Q = Matrix::Zero(n, n);
    for (Index o = 0; o < q; ++o)
      c.design.Q(nm + o, nm + o) = l.output_weight.at(outs[static_cast<std::size_t>(o)].name);
  }
  c.design.rate_weight.resize(m);
  for (Index i = 0; i < m; ++i) c.design.rate_weight(i) = l.rate_weight.at(ins[static_cast<std::size_t>(i)].name);
  c.design.alpha = l.alpha;
  c.design.beta = l.beta;
  c.design.quadrature_intervals = l.quadrature_intervals;
  c.du_min.resize(m);
  c.du_max.resize(m);
  c.u_min.resize(m);
  c.u_max.resize(m);
  for (Index i = 0; i < m; ++i) {
    const auto& lim = l.constraints.at(ins[static_cast<std::size_t>(i)].name);
    c.du_min(i) = lim.rate_min;
    c.du_max(i) = lim.rate_max;
    c.u_min(i) = lim.min[0];
    c.u_max(i) = lim.max[0];
  }
  c.y_min.resize(q);
  c.y_max.resize(q);
  for (Index o = 0; o < q; ++o) {
    const auto& lim = l.constraints.at(outs[static_cast<std::size_t>(o)].name);
    c.y_min(o) = lim.min[0];
    c.y_max(o) = lim.max[0];
  }
  c.lead_times = l.lead_times;
  c.soft_output_limits = l.soft_output_limits;
  c.soft_linear_penalty = l.soft_penalty;
  c.soft_quadratic_penalty = l.soft_quadratic_penalty;
  c.solver = l.solver == "hildreth" ? control::LaguerreSolver::kHildreth : control::LaguerreSolver::kActiveSet;
  c.qp.max_iterations = l.qp_max_iterations;
  c.qp.primal_tolerance = l.qp_tolerance;
  c.hildreth.max_sweeps = l.hildreth_max_sweeps;
  c.hildreth.tolerance = l.hildreth_tolerance;
  c.fallback = l.fallback;
  c.observer = l.state == "observer";
  c.process_noise = l.process_noise;
  c.measurement_noise = l.measurement_noise;
  c.discretisation =
      l.discretisation == "euler" ? control::ObserverDiscretisation::kEuler : control::ObserverDiscretisation::kExact;
  c.initial_input = s.plant.initial_input;
  return c;
}

RunSetup BuildRun(const Scenario& s) {
  RunSetup r;
  try {
    r.plant = BuildPlant(s);
    if (s.controller.type == "laguerre")
      r.controller =
          std::make_unique<control::LaguerreController>(ToLti(s.plant.model).model, BuildLaguerreSettings(s));
    else if (s.controller.type == "lqr" || s.controller.type == "rhlq")
      r.controller = std::make_unique<control::LqController>(BuildLqSettings(s));
    else if (s.controller.type == "pid")
      r.controller = std::make_unique<control::PidController>(BuildPidSettings(s));
    else if (s.controller.type == "mpc")
      r.controller =
          std::make_unique<control::DiscreteMpcController>(ToLti(s.plant.model).model, BuildDiscreteMpcSettings(s));
    else
      r.controller = std::make_unique<control::DmcController>(BuildDmcModel(s), BuildDmcSettings(s));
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
  // Design review: a step model that has not settled within N predicts a wrong steady state.
  if (const auto* dmc = dynamic_cast<const control::DmcController*>(r.controller.get())) {
    const auto& d = dmc->design();
    const auto& S = d.S;
    for (int o = 0; o < d.ny; ++o) {
      const auto& name = s.plant.outputs[static_cast<std::size_t>(o)].name;
      if (std::find(s.controller.dmc.integrating_outputs.begin(), s.controller.dmc.integrating_outputs.end(), name) !=
          s.controller.dmc.integrating_outputs.end())
        continue;
      for (int i = 0; i < d.nu; ++i) {
        double largest = 0.0;
        for (int k = 1; k <= d.N; ++k) largest = std::max(largest, std::abs(S(k * d.ny + o, i)));
        if (largest == 0.0 || d.N < 2) continue;
        const double change = std::abs(S(d.N * d.ny + o, i) - S((d.N - 1) * d.ny + o, i)) / largest;
        if (change > 1e-3)
          r.warnings.push_back(fmt::format(
              "{}: controller.model_horizon: the step response from {} to {} has not settled at N = {} (the last "
              "coefficient still changes by {:.2g} of the largest); increase model_horizon, or list {} in "
              "controller.integrating_outputs if it integrates",
              s.source, s.plant.inputs[static_cast<std::size_t>(i)].name, name, d.N, change, name));
      }
    }
  }
  r.settings.duration = s.simulation.duration;
  r.settings.sample_period = s.simulation.sample_time;
  r.settings.integrator = s.simulation.integrator;
  r.settings.dense_subdivisions = s.output.dense_subdivisions;  // indices on the continuous output
  detail::ApplyMission(s, r);  // sensors, seed, trace columns, turbulence: build_mission.cpp
  if (s.estimator.enabled) {   // top-level estimator: (build_lq.cpp)
    try {
      r.settings.estimator = BuildEstimator(s);
    } catch (const std::exception& e) {
      throw ScenarioError(s.source, "estimator", std::string("the Kalman filter design failed: ") + e.what());
    }
    for (const auto& x : s.plant.states) r.settings.estimated_states.push_back(x.name);
  }
  return r;
}

}  // namespace uavmpc::scenario
