// The top-level blocks of realistic missions (issue 5): seed, actuators, sensors
// (docs/scenario-reference.md). Plant saturation (actuators:) is separate from the controller's limits.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "loader_detail.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario::detail {
namespace {

template <typename Each>
void ByName(const Node& block, const std::vector<std::string>& names, const char* what, Each each) {
  if (!block.defined()) return;
  if (!block.is_map()) block.FailGot(std::string("must be a map ") + what + " name -> settings");
  for (const auto& key : block.keys()) {
    const Node v = block[key];
    if (std::find(names.begin(), names.end(), key) == names.end())
      v.Fail(std::string("unknown ") + what + SuggestName(key, names));
    if (!v.is_map()) v.FailGot("must be a map of settings");
    each(key, v);
  }
}

double NonNegative(const Node& n, const char* unit) {
  const double v = n.AsFinite();
  if (!(v >= 0)) n.FailGot(std::string("must be >= 0 ") + unit);
  return v;
}

}  // namespace

void ParseMission(const Node& root, Scenario& s) {
  auto& m = s.mission;
  const Node seed = root["seed"];
  if (seed.defined()) {
    const double v = seed.AsFinite();
    if (!(v >= 0 && v <= 9007199254740992.0 && std::floor(v) == v))
      seed.FailGot("must be an integer between 0 and 2^53");
    m.seed = static_cast<std::uint64_t>(v);
  }

  std::vector<std::string> ins, outs;
  for (const auto& i : s.plant.inputs) ins.push_back(i.name);
  for (const auto& o : s.plant.outputs) outs.push_back(o.name);

  ByName(root["actuators"], ins, "input", [&](const std::string& name, const Node& v) {
    v.CheckKeys({"min", "max", "rate_max", "time_constant", "computation_delay"});
    ActuatorSpec a;
    if (v["min"].defined()) a.min = v["min"].AsDouble();
    if (v["max"].defined()) a.max = v["max"].AsDouble();
    if (a.min > a.max) v.Fail(fmt::format("min must not exceed max (got min {} > max {})", a.min, a.max));
    if (a.min == std::numeric_limits<double>::infinity() || a.max == -std::numeric_limits<double>::infinity())
      v.Fail("min cannot be +inf and max cannot be -inf");
    const Node rate = v["rate_max"];
    if (rate.defined()) {
      a.rate_max = rate.AsDouble();
      if (!(a.rate_max > 0)) rate.FailGot("must be > 0 (unit/s; omit it for no rate limit)");
    }
    const Node tau = v["time_constant"];
    if (tau.defined()) a.time_constant = NonNegative(tau, "s (0: no servo lag)");
    a.computation_delay = v.Bool("computation_delay", false);
    const auto& u0 = s.plant.initial_input;
    const auto idx = static_cast<Index>(std::find(ins.begin(), ins.end(), name) - ins.begin());
    if (u0(idx) < a.min || u0(idx) > a.max)
      v.Fail(fmt::format("plant.initial_input {} = {} lies outside the actuator limits [{}, {}]", name, u0(idx), a.min,
                         a.max));
    m.actuators[name] = a;
  });

  ByName(root["sensors"], outs, "output", [&](const std::string& name, const Node& v) {
    v.CheckKeys({"noise_std", "bias", "quantization"});
    SensorSpec sn;
    if (v["noise_std"].defined()) sn.noise_std = NonNegative(v["noise_std"], "(output unit)");
    if (v["bias"].defined()) sn.bias = v["bias"].AsFinite();
    if (v["quantization"].defined()) sn.quantization = NonNegative(v["quantization"], "(output unit; 0: none)");
    m.sensors[name] = sn;
  });

  const Node tb = root["turbulence"];
  if (tb.defined()) {
    if (!tb.is_map()) tb.FailGot("must be a map");
    tb.CheckKeys({"model", "severity", "wind_speed_6m", "altitude", "airspeed", "wingspan", "noise_sample_time",
                  "fade_in", "coupling"});
    TurbulenceSpec t;
    auto& c = t.conditions;
    const Node model = tb["model"];
    if (model.defined()) {
      const std::string v = model.AsString();
      if (v == "dryden_8785c")
        c.model = signals::TurbulenceModel::kDryden8785C;
      else if (v == "dryden_1797")
        c.model = signals::TurbulenceModel::kDryden1797;
      else if (v == "von_karman")
        c.model = signals::TurbulenceModel::kVonKarman;
      else
        model.FailGot("must be dryden_8785c, dryden_1797 or von_karman");
    }
    const Node sev = tb["severity"];
    if (sev.defined()) {
      const std::string v = sev.AsString();
      if (v == "light")
        c.severity = signals::Severity::kLight;
      else if (v == "moderate")
        c.severity = signals::Severity::kModerate;
      else if (v == "severe")
        c.severity = signals::Severity::kSevere;
      else
        sev.FailGot("must be light, moderate or severe");
    }
    const Node w20 = tb["wind_speed_6m"];
    if (w20.defined()) c.wind_speed_6m = NonNegative(w20, "m/s");
    c.altitude = NonNegative(tb.Required("altitude"), "m");
    const Node V = tb.Required("airspeed");
    c.airspeed = V.AsFinite();
    if (!(c.airspeed > 0)) V.FailGot("must be > 0 m/s");
    const Node b = tb.Required("wingspan");
    c.wingspan = b.AsFinite();
    if (!(c.wingspan > 0)) b.FailGot("must be > 0 m");
    const double dt = s.simulation.sample_time;
    const Node tn = tb["noise_sample_time"];
    if (tn.defined()) {
      t.noise_sample_time = tn.AsFinite();
      const double ratio = dt / t.noise_sample_time;
      if (!(t.noise_sample_time > 0) || ratio < 1 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
        tn.FailGot(fmt::format("must divide the sample time {} s into a whole number of periods", dt));
      t.noise_sample_time = dt / std::round(ratio);
    } else {
      t.noise_sample_time = dt / std::ceil(dt / 0.01 - 1e-9);  // ≤ 0.01 s (docs/missions.md, "Exact discretisation")
    }
    if (tb["fade_in"].defined()) t.fade_in = NonNegative(tb["fade_in"], "s (0: none)");
    const Node cp = tb["coupling"];
    if (cp.defined()) {
      if (s.plant.model.kind != ModelSpec::Kind::kStateSpace)
        cp.Fail(
            "needs a state_space plant (for a transfer function, use a disturbance with signal {type: "
            "turbulence, gust: ...} and a filter)");
      std::vector<std::string> states;
      for (const auto& x : s.plant.states) states.push_back(x.name);
      ByName(cp, {"u", "v", "w", "p", "r"}, "gust", [&](const std::string& gust, const Node& v) {
        v.CheckKeys({"state", "exclude", "gain"});
        GustCoupling g;
        const Node st = v.Required("state");
        g.state = st.AsString();
        if (std::find(states.begin(), states.end(), g.state) == states.end())
          st.Fail("unknown plant state '" + g.state + "'" + SuggestName(g.state, states));
        const Node ex = v["exclude"];
        if (ex.defined()) {
          ex.RequireSequence();
          for (std::size_t k = 0; k < ex.size(); ++k) {
            const std::string e = ex.at(k).AsString();
            if (std::find(states.begin(), states.end(), e) == states.end())
              ex.at(k).Fail("unknown plant state '" + e + "'" + SuggestName(e, states));
            g.exclude.push_back(e);
          }
        }
        if (v["gain"].defined()) g.gain = v["gain"].AsFinite();
        t.coupling[gust] = g;
      });
    }
    m.turbulence = t;
  }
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

}  // namespace uavmpc::scenario::detail
