// The schema of the top-level blocks of realistic missions (issue 5): seed, actuators, sensors,
// turbulence. Plant saturation (actuators:) is separate from the controller's limits.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "loader_detail.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace schema {
namespace {

/// What a fault the controller is told of needs (sim/fault.hpp): an mpc controller for an actuator,
/// an estimator for a sensor.
void CheckDetection(const Node& entry, const FaultSpec& f, const std::string& name, const Scenario& s) {
  if (!f.detected) return;
  const auto ins = detail::Names(s.plant.inputs);
  const bool input = std::find(ins.begin(), ins.end(), name) != ins.end();
  const std::string type(ControllerType(s.controller));
  if (input && type != "mpc")
    entry["detected"].Fail(fmt::format(
        "a detected actuator fault reconfigures the controller, which type mpc does and type {} cannot (set "
        "detected: false to fly the fault unannounced)",
        type));
  if (!input && !s.estimator.enabled)
    entry["detected"].Fail(
        "a detected sensor fault runs the estimator on the remaining sensors: the scenario needs an `estimator:` "
        "block");
}

/// A finite number >= 0 ("must be >= 0 <unit>").
Double NonNegative(const char* name, double* field, const std::string& unit) {
  return std::move(Double(name, field).AtLeast(0.0, "must be >= 0 " + unit));
}
}  // namespace

void Serialize(Archive& a, ActuatorSpec& act, const std::string& input, const Scenario& s) {
  const Node entry = a.node();
  a.Visit(Double("min", &act.min).AllowInf().Doc("position limit [input unit] (plant.initial_input must lie within)"));
  a.Visit(Double("max", &act.max)
              .AllowInf()
              .Then([&act, entry](const Node&) {
                if (act.min > act.max)
                  entry.Fail(fmt::format("min must not exceed max (got min {} > max {})", act.min, act.max));
                if (act.min == kInf || act.max == -kInf) entry.Fail("min cannot be +inf and max cannot be -inf");
              })
              .Doc("position limit [input unit]"));
  a.Visit(Double("rate_max", &act.rate_max)
              .AllowInf()
              .Positive("must be > 0 (unit/s; omit it for no rate limit)")
              .Doc("rate limit [input unit/s] > 0"));
  a.Visit(NonNegative("time_constant", &act.time_constant, "s (0: no servo lag)")
              .Doc("first-order servo lag τ [s] ≥ 0; 0: none"));
  a.Visit(Bool("computation_delay", &act.computation_delay)
              .Doc("the command computed at t_k is applied at t_{k+1} (an extra input dead time Δt, which the "
                   "controller does not know)"));
  if (!a.parsing()) return;
  if (s.simulation.integrator.method == ode::Method::kZoh && (std::isfinite(act.rate_max) || act.time_constant > 0.0))
    entry.Fail(
        "has a rate limit or a servo lag, an ODE state that simulation.integrator.method zoh cannot propagate "
        "(use bdf or adams, or keep only min/max)");
  const auto ins = detail::Names(s.plant.inputs);
  const auto& u0 = s.plant.initial_input;
  const auto idx = static_cast<Index>(std::find(ins.begin(), ins.end(), input) - ins.begin());
  if (u0(idx) < act.min || u0(idx) > act.max)
    entry.Fail(fmt::format("plant.initial_input {} = {} lies outside the actuator limits [{}, {}]", input, u0(idx),
                           act.min, act.max));
}

void Serialize(Archive& a, SensorSpec& sn) {
  a.Visit(NonNegative("noise_std", &sn.noise_std, "(output unit)")
              .Doc("σ of white Gaussian noise, one draw per sample [output unit]"));
  a.Visit(Double("bias", &sn.bias).Doc("constant bias [output unit]"));
  a.Visit(NonNegative("quantization", &sn.quantization, "(output unit; 0: none)")
              .Doc("resolution q > 0: y_m = q·round(·/q) [output unit]; 0: none"));
}

void Serialize(Archive& a, FaultSpec& f, const std::string& signal, const Scenario& s) {
  const auto ins = detail::Names(s.plant.inputs), outs = detail::Names(s.plant.outputs);
  const bool input = std::find(ins.begin(), ins.end(), signal) != ins.end();
  const bool output = !input && std::find(outs.begin(), outs.end(), signal) != outs.end();
  std::vector<std::string> types;  // what this signal can suffer (both kinds for the reference table)
  if (!output) types.insert(types.end(), {"stuck", "hold", "float", "effectiveness"});
  if (!input) types.insert(types.end(), {"dropout", "freeze", "bias"});
  a.Visit(String("type", &f.type)
              .Required()
              .ParseFirst()
              .Check([types, input, output](const Node& t, const std::string& v) {
                if (std::find(types.begin(), types.end(), v) != types.end()) return;
                t.Fail(fmt::format("unknown {}fault '{}'{}",
                                   input    ? "actuator "
                                   : output ? "sensor "
                                            : "",
                                   v, Suggest(v, types)));
              })
              .Doc("an input's: `stuck` (at `position`), `hold` (at its position when it fails), `float` (no "
                   "control moment), `effectiveness` (scaled by `factor`); an output's: `dropout` (reads "
                   "`reading`), `freeze` (keeps its last reading), `bias` (jumps by `bias`)"));
  a.Visit(Double("time", &f.time).Required().AtLeast(0.0, "must be >= 0 s").Doc("t_f [s] ≥ 0: when it strikes"));
  // A value key belongs to one type: required there, refused with another.
  auto only = [&f](const char* type, bool required) {
    return [&f, type, required](const Node& n) {
      if (f.type.empty()) return;  // the type's own error comes first
      if (n.defined() && f.type != type)
        n.Fail(fmt::format("is only used with type {} (this fault is {})", type, f.type));
      if (required && !n.defined() && f.type == type) n.Fail(fmt::format("is required with type {}", type));
    };
  };
  a.Visit(Double("position", &f.position)
              .Before(only("stuck", true))
              .EmitIf(f.type == "stuck")
              .Doc("stuck: the jammed position [input unit]")
              .DefaultText("required with stuck"));
  a.Visit(Double("factor", &f.factor)
              .Before(only("effectiveness", true))
              .Check([](const double& v) { return v >= 0.0 && v <= 1.0; }, "must lie in [0, 1]")
              .EmitIf(f.type == "effectiveness")
              .Doc("effectiveness: k ∈ [0, 1], the applied input is k times the servo's (0: lost)")
              .DefaultText("required with effectiveness"));
  a.Visit(Double("bias", &f.bias)
              .Before(only("bias", true))
              .EmitIf(f.type == "bias")
              .Doc("bias: the jump of the reading [output unit]")
              .DefaultText("required with bias"));
  a.Visit(Double("reading", &f.reading)
              .Before(only("dropout", false))
              .EmitIf(f.type == "dropout")
              .Doc("dropout: what the lost sensor reads [output unit]"));
  a.Visit(Bool("detected", &f.detected)
              .Doc("the controller is told: an actuator's reconfigures the MPC (type mpc), a sensor's runs the "
                   "estimator on the remaining sensors and feeds the controller its estimate of the output"));
  a.Visit(NonNegative("detection_delay", &f.detection_delay, "s")
              .Doc("[s] ≥ 0 from t_f to the reconfiguration (at the first sample at or after t_f + delay); "
                   "ignored when not detected, so that a sweep can switch `detected` alone"));
}

namespace {
void Serialize(Archive& a, GustCoupling& g, const std::vector<std::string>& states) {
  a.Visit(String("state", &g.state)
              .Required()
              .Check([states](const Node& st, const std::string& v) {
                if (std::find(states.begin(), states.end(), v) == states.end())
                  st.Fail("unknown plant state '" + v + "'" + Suggest(v, states));
              })
              .Doc("the state whose A column the gust enters through (−gain·A[:, state])"));
  a.Visit(NameList("exclude", &g.exclude, states, "plant state")
              .Doc("states whose rows of that column are zeroed (kinematic terms)")
              .DefaultText("none"));
  a.Visit(Double("gain", &g.gain).Doc("plant unit per gust unit (m/s or rad/s)"));
}
}  // namespace

void Serialize(Archive& a, TurbulenceSpec& t, const Scenario& s) {
  using signals::Severity;
  using signals::TurbulenceModel;
  auto& c = t.conditions;
  a.Visit(Choice<TurbulenceModel>("model", &c.model,
                                  {{"dryden_8785c", TurbulenceModel::kDryden8785C},
                                   {"dryden_1797", TurbulenceModel::kDryden1797},
                                   {"von_karman", TurbulenceModel::kVonKarman}},
                                  "must be dryden_8785c, dryden_1797 or von_karman")
              .Doc("`dryden_8785c`, `dryden_1797` (the same spectra with the handbook's half scale lengths) or "
                   "`von_karman` (rational approximation, 0.96–0.97 σ²)"));
  a.Visit(
      Choice<Severity>("severity", &c.severity,
                       {{"light", Severity::kLight}, {"moderate", Severity::kModerate}, {"severe", Severity::kSevere}},
                       "must be light, moderate or severe")
          .Doc("`light`, `moderate`, `severe`: the high-altitude probability of exceedance (10⁻², 10⁻³, 10⁻⁵) "
               "and the default wind at 6 m (15, 30, 45 kt)"));
  a.Visit(NonNegative("wind_speed_6m", &c.wind_speed_6m, "m/s")
              .EmitIf(c.wind_speed_6m >= 0)
              .Doc("W20 [m/s]: low-altitude intensity σ_w = 0.1 W20")
              .DefaultText("from `severity`"));
  a.Visit(NonNegative("altitude", &c.altitude, "m")
              .Required()
              .Doc("h [m] above ground: < 1000 ft low-altitude model, > 2000 ft the POE table, linear blend between"));
  a.Visit(Double("airspeed", &c.airspeed).Required().Positive("must be > 0 m/s").Doc("V [m/s] > 0"));
  a.Visit(Double("wingspan", &c.wingspan).Required().Positive("must be > 0 m").Doc("b [m] > 0 (rotary gusts)"));
  const double dt = s.simulation.sample_time;
  a.Visit(Double("noise_sample_time", &t.noise_sample_time)
              .Check([dt](const Node& tn, const double& v) {
                const double ratio = dt / v;
                if (!(v > 0) || ratio < 1 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
                  tn.FailGot(fmt::format("must divide the sample time {} s into a whole number of periods", dt));
              })
              .Then([&t, dt](const Node& tn) {
                if (tn.defined())
                  t.noise_sample_time = dt / std::round(dt / t.noise_sample_time);
                else
                  t.noise_sample_time =
                      dt / std::ceil(dt / 0.01 - 1e-9);  // ≤ 0.01 s (docs/missions.md, "Exact discretisation")
              })
              .Doc("T_n [s]: Δt divided by a whole number; the gusts are exact samples of the continuous process "
                   "every T_n, held in between")
              .DefaultText("Δt / ceil(Δt / 0.01 s)"));
  a.Visit(NonNegative("fade_in", &t.fade_in, "s (0: none)")
              .Doc("[s]: gusts scaled by min(1, t/fade_in), so an aircraft trimmed in still air is not hit by a gust "
                   "step at t = 0"));
  const auto states = detail::Names(s.plant.states);
  a.Visit(
      NamedMaps<GustCoupling>("coupling", &t.coupling, {"u", "v", "w", "p", "r"},
                              [states](Archive& b, GustCoupling& g, const std::string&) { Serialize(b, g, states); })
          .Unknown("unknown gust")
          .NotMap("must be a map gust name -> settings")
          .EntryNotMap("must be a map of settings")
          .OmitEmpty()
          .Before([&s](const Node& cp) {
            if (cp.defined() && s.plant.model.kind != ModelSpec::Kind::kStateSpace)
              cp.Fail(
                  "needs a state_space plant (for a transfer function, use a disturbance with signal {type: "
                  "turbulence, gust: ...} and a filter)");
          })
          .DocEntries({{"<gust>", "u"}})
          .DefaultText("none"));
}

void Serialize(Archive& a, MissionSpec& m, const Scenario& s) {
  a.Visit(Custom(
              "seed",
              [&m](const Node& seed) {
                if (!seed.defined()) return;
                constexpr std::uint64_t kMax = std::uint64_t{1} << 53;  // exact in a double (JSON, CSV)
                const std::string text = seed.is_scalar() ? seed.AsString() : std::string();
                if (!text.empty() && text.size() <= 20 &&
                    std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
                  // Integers are read exactly: as a double, 2^53 + 1 would silently become 2^53.
                  const unsigned long long v = text.size() <= 19 ? std::stoull(text) : kMax + 1;
                  if (v > kMax) seed.FailGot("must be an integer between 0 and 2^53");
                  m.seed = v;
                  return;
                }
                const double v = seed.AsFinite();  // 1e6 and the like
                if (!(v >= 0 && v < 9007199254740992.0 && std::floor(v) == v))
                  seed.FailGot("must be an integer between 0 and 2^53");
                m.seed = static_cast<std::uint64_t>(v);
              },
              [&m](YAML::Emitter& e) { e << m.seed; })
              .Doc("integer 0 … 2^53 seeding the sensor noise and the turbulence (two separate streams; same seed → "
                   "bit-identical trace)")
              .DefaultText("`1`"));
  a.Visit(NamedMaps<ActuatorSpec>(
              "actuators", &m.actuators, detail::Names(s.plant.inputs),
              [&s](Archive& b, ActuatorSpec& act, const std::string& input) { Serialize(b, act, input, s); })
              .Unknown("unknown input")
              .NotMap("must be a map input name -> settings")
              .EntryNotMap("must be a map of settings")
              .OmitEmpty()
              .Doc("map input name → actuator model (plant saturation, rate limit, servo lag, computation delay)")
              .DefaultText("ideal actuators"));
  a.Visit(NamedMaps<SensorSpec>("sensors", &m.sensors, detail::Names(s.plant.outputs),
                                [](Archive& b, SensorSpec& sn, const std::string&) { Serialize(b, sn); })
              .Unknown("unknown output")
              .NotMap("must be a map output name -> settings")
              .EntryNotMap("must be a map of settings")
              .OmitEmpty()
              .Doc("map output name → sensor model (white noise, bias, quantisation)")
              .DefaultText("ideal sensors"));
  bool turbulence = m.turbulence.has_value();
  TurbulenceSpec t = m.turbulence.value_or(TurbulenceSpec{});
  a.Visit(Map("turbulence", [&](Archive& b) { Serialize(b, t, s); })
              .Optional(&turbulence)
              .NotMap("must be a map")
              .Doc("Dryden / von Kármán turbulence field")
              .DefaultText("none"));
  if (a.parsing() && turbulence) m.turbulence = t;
  std::vector<std::string> signals = detail::Names(s.plant.inputs);
  for (const auto& o : detail::Names(s.plant.outputs)) signals.push_back(o);
  const Node root = a.node();
  a.Visit(
      NamedMaps<FaultSpec>("faults", &m.faults, signals,
                           [&s](Archive& b, FaultSpec& f, const std::string& name) { Serialize(b, f, name, s); })
          .Unknown("unknown input or output")
          .NotMap("must be a map input or output name -> fault")
          .EntryNotMap("must be a map of settings")
          .OmitEmpty()
          .Check([&s](const Node& entry, FaultSpec& f, const std::string& name) { CheckDetection(entry, f, name, s); })
          .DocEntries({{"<input>", s.plant.inputs.empty() ? "u" : s.plant.inputs.front().name},
                       {"<output>", s.plant.outputs.empty() ? "y" : s.plant.outputs.front().name}})
          .Doc("map input or output name → a fault from a time t_f (actuator: stuck, hold, float, "
               "effectiveness; sensor: dropout, freeze, bias), told to the controller or not")
          .DefaultText("none"));
  if (!a.parsing() || !s.estimator.enabled) return;
  // The estimator must keep a sensor after every detected sensor fault.
  std::size_t left = s.estimator.measured.size();
  for (const auto& [name, f] : m.faults) {
    const auto& measured = s.estimator.measured;
    if (!f.detected || std::find(measured.begin(), measured.end(), name) == measured.end()) continue;
    if (--left == 0)
      root["faults"][name]["detected"].Fail(
          "the estimator would have no sensor left after this detected fault (estimator.measured lists only "
          "failed outputs)");
  }
}

}  // namespace schema

namespace detail {

void CheckMissionSignals(const Node& root, const Scenario& s) {
  const auto& m = s.mission;
  // Turbulence gusts as disturbance signals need the block; references cannot be random gusts.
  auto uses_turbulence = [](const signals::Signal& sig) {
    for (const auto& c : sig.components())
      if (c.kind == signals::SignalComponent::Kind::kHeld) return true;
    return false;
  };
  for (const auto& d : s.disturbances)
    if (uses_turbulence(d.signal) && !m.turbulence)
      root["disturbances"].Fail("disturbance '" + d.name +
                                "' uses a turbulence gust but the scenario has no "
                                "'turbulence' block");
  for (const auto& [name, sig] : s.references)
    if (uses_turbulence(sig)) root["references"][name].Fail("a reference cannot be a turbulence gust");
}

}  // namespace detail
}  // namespace uavmpc::scenario
