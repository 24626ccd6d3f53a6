// From the scenario's mission blocks (seed, actuators, sensors, turbulence) to the simulator's
// models and signals.
#include <algorithm>
#include <cmath>

#include "loader_detail.hpp"
#include "signals/turbulence.hpp"

namespace uavmpc::scenario::detail {
namespace {
Index StateIndex(const Scenario& s, const std::string& name) {
  for (std::size_t i = 0; i < s.plant.states.size(); ++i)
    if (s.plant.states[i].name == name) return static_cast<Index>(i);
  return -1;
}
/// The seed of the turbulence noise: a different stream from the sensors' (same top-level seed).
std::uint64_t TurbulenceSeed(std::uint64_t seed) { return seed ^ 0x9E3779B97F4A7C15ULL; }
}  // namespace

void ApplyActuators(const Scenario& s, sim::PlantModel& plant) {
  const auto& acts = s.mission.actuators;
  const std::size_t nu = s.plant.inputs.size();
  if (!acts.empty()) {
    plant.actuators.assign(nu, sim::ActuatorModel{});
    if (plant.input_delays.empty()) plant.input_delays.assign(static_cast<std::size_t>(plant.model.num_inputs()), 0.0);
    for (std::size_t i = 0; i < nu; ++i) {
      const auto it = acts.find(s.plant.inputs[i].name);
      if (it == acts.end()) continue;
      const auto& a = it->second;
      plant.actuators[i] = sim::ActuatorModel{a.min, a.max, a.rate_max, a.time_constant};
      // The one-sample computation delay: u(t_k) reaches the actuator at t_{k+1} (on every channel of u).
      if (a.computation_delay)
        for (Index c = 0; c < plant.num_control_inputs; ++c)
          if (sim::CommandOf(plant.input_sources, c) == static_cast<Index>(i))
            plant.input_delays[static_cast<std::size_t>(c)] += s.simulation.sample_time;
    }
  }
  // Turbulence coupling into a state-space plant (docs/missions.md, "Gusts on a state-space plant"): the aerodynamic
  // terms act on air-relative motion, x_s − g, so gust g adds the input column −gain·A[:, s] with the kinematic rows
  // (exclude) zeroed; e.g. for eq. 48: v_g → −A[:, v], p_g → −A[:, p] without the φ row, r_g → −A[:, r] without the v
  // (U₀ r) and φ rows.
  if (s.mission.turbulence && !s.mission.turbulence->coupling.empty()) {
    const auto& big = plant.model;
    const Matrix& A0 = s.plant.model.A;
    const Index nx = big.num_states(), nm = A0.rows();
    const Index extra = static_cast<Index>(s.mission.turbulence->coupling.size());
    Matrix B(nx, big.num_inputs() + extra);
    B << big.B(), Matrix::Zero(nx, extra);
    Matrix D(big.num_outputs(), big.num_inputs() + extra);
    D << big.D(), Matrix::Zero(big.num_outputs(), extra);
    Index col = big.num_inputs();
    for (const auto& [gust, g] : s.mission.turbulence->coupling) {
      Vector b = -g.gain * A0.col(StateIndex(s, g.state));
      for (const auto& e : g.exclude) b(StateIndex(s, e)) = 0.0;
      B.block(0, col, nm, 1) = b;
      ++col;
    }
    plant.model = models::ContinuousLti(big.A(), B, big.C(), D);
    if (plant.input_delays.empty()) plant.input_delays.assign(static_cast<std::size_t>(big.num_inputs()), 0.0);
    plant.input_delays.resize(static_cast<std::size_t>(B.cols()), 0.0);
  }
}

void ApplyMission(const Scenario& s, RunSetup& run) {
  run.settings.seed = s.mission.seed;
  run.names.applied_inputs = !s.mission.actuators.empty();
  if (!s.mission.sensors.empty()) {
    run.names.measured_outputs = true;
    run.settings.sensors.assign(s.plant.outputs.size(), sim::SensorModel{});
    for (std::size_t o = 0; o < s.plant.outputs.size(); ++o) {
      const auto it = s.mission.sensors.find(s.plant.outputs[o].name);
      if (it != s.mission.sensors.end())
        run.settings.sensors[o] = sim::SensorModel{it->second.noise_std, it->second.bias, it->second.quantization};
    }
  }
  if (!s.mission.turbulence) return;
  const auto& t = *s.mission.turbulence;
  const double dt = s.simulation.sample_time;
  const int msub = static_cast<int>(std::lround(dt / t.noise_sample_time));
  run.settings.disturbance_substeps = msub;
  // One gust sample per noise period over the run (the gusts are held over each period).
  const Index count = sim::NumSamples(s.simulation.duration, dt) * msub + 1;
  signals::TurbulenceGenerator gen(t.conditions, t.noise_sample_time, TurbulenceSeed(s.mission.seed));
  Matrix g = gen.Generate(count);
  if (t.fade_in > 0)  // gusts ramp in over fade_in: the aircraft starts trimmed in still air
    for (Index j = 0; j < count; ++j)
      g.col(j) *= std::min(1.0, static_cast<double>(j) * t.noise_sample_time / t.fade_in);
  auto gust_index = [](const std::string& name) {
    for (int k = 0; k < signals::kNumGusts; ++k)
      if (name == signals::GustName(k)) return k;
    return 0;
  };
  auto held = [&](const std::string& gust, double gain) {
    signals::SignalComponent c;
    c.kind = signals::SignalComponent::Kind::kHeld;
    c.source = "turbulence";
    c.column = gust;
    c.value = gain;
    c.width = t.noise_sample_time;
    const Vector row = g.row(gust_index(gust)).transpose();
    c.values.assign(row.data(), row.data() + row.size());
    return c;
  };
  // Disturbances whose signal is a gust (e.g. the roll-rate transfer function through a filter).
  for (auto& sig : run.disturbances) {
    auto parts = sig.components();
    bool changed = false;
    for (auto& c : parts)
      if (c.kind == signals::SignalComponent::Kind::kHeld && c.source == "turbulence") {
        c = held(c.column, c.value);
        changed = true;
      }
    if (changed) sig = signals::Signal(parts);
  }
  // Coupled gusts: the extra plant inputs added by ApplyActuators, in the same (map) order.
  for (const auto& [gust, cp] : t.coupling) {
    run.disturbances.push_back(signals::Signal({held(gust, 1.0)}));
    run.names.disturbances.push_back("gust_" + gust);
  }
}

}  // namespace uavmpc::scenario::detail
