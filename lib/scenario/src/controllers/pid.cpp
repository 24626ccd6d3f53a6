// The row of `controller.type: pid` (controllers/pid.hpp): its keys, checks, emission and design.
#include "scenario/controllers/pid.hpp"

#include <cmath>

#include "control/pid/pid_controller.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace detail {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
}  // namespace

void ParseController(const Node& c, PidSpec& p, const Scenario& s, const Node& root) {
  c.CheckKeys(
      {"type", "outer", "inner", "yaw_damper", "constraints", "anti_windup", "tracking_time", "discretisation"});
  RejectDeadTimeAndFeedForward(s, root, "pid");
  const auto outs = Names(s.plant.outputs), ins = Names(s.plant.inputs);
  auto loop = [&](const Node& n, PidLoopSpec& L, bool has_input, bool full) {
    if (!n.defined()) return;
    n.RequireMap();
    if (full && has_input)
      n.CheckKeys({"output", "input", "kp", "ki", "kd", "tf"});
    else if (full)
      n.CheckKeys({"output", "kp", "ki", "kd", "tf", "limit"});
    else
      n.CheckKeys({"output", "input", "kp", "washout"});
    L.enabled = true;
    const Node o = n.Required("output");
    L.output = o.AsString();
    if (!Contains(outs, L.output)) o.Fail("unknown output '" + L.output + "'" + SuggestName(L.output, outs));
    if (has_input) {
      const Node i = n.Required("input");
      L.input = i.AsString();
      if (!Contains(ins, L.input)) i.Fail("unknown input '" + L.input + "'" + SuggestName(L.input, ins));
    }
    L.kp = n.Double("kp", 0.0);
    if (!std::isfinite(L.kp)) n["kp"].FailGot("must be finite");
    if (!full) {
      L.washout = n.Double("washout", 0.0);
      if (!(L.washout >= 0) || !std::isfinite(L.washout))
        n["washout"].FailGot("the washout time constant must be >= 0 s");
    }
    if (full) {
      L.ki = n.Double("ki", 0.0);
      L.kd = n.Double("kd", 0.0);
      L.tf = n.Double("tf", 0.0);
      if (!std::isfinite(L.kp) || !std::isfinite(L.ki) || !std::isfinite(L.kd)) n.Fail("kp, ki, kd must be finite");
      if (!(L.tf >= 0) || !std::isfinite(L.tf)) n["tf"].FailGot("the derivative filter time constant must be >= 0 s");
      if (L.kd != 0 && L.tf == 0 && p.discretisation == "tustin")
        n["kd"].Fail("a derivative term needs a filter time constant tf > 0 with the Tustin discretisation");
      if (!has_input) {
        L.limit = n.Double("limit", kInf);
        if (!(L.limit > 0)) n["limit"].FailGot("must be > 0 (|rate command|)");
      }
    }
  };
  const Node disc = c["discretisation"];
  if (disc.defined()) {
    p.discretisation = disc.AsString();
    if (p.discretisation != "tustin" && p.discretisation != "backward_euler")
      disc.FailGot("must be 'tustin' or 'backward_euler'");
  }
  loop(c["outer"], p.outer, false, true);
  loop(c.Required("inner"), p.inner, true, true);
  loop(c["yaw_damper"], p.yaw_damper, true, false);
  if (p.yaw_damper.enabled && p.yaw_damper.input == p.inner.input)
    c["yaw_damper"]["input"].Fail("must differ from the inner loop's input '" + p.inner.input + "'");
  ParseInputLimits(c["constraints"], ins, p.u_min, p.u_max);
  const Node aw = c["anti_windup"];
  if (aw.defined()) {
    p.anti_windup = aw.AsString();
    if (p.anti_windup != "clamping" && p.anti_windup != "back_calculation" && p.anti_windup != "none")
      aw.FailGot("must be 'clamping', 'back_calculation' or 'none'");
  }
  const Node tt = c["tracking_time"];
  if (tt.defined()) p.tracking_time = tt.AsFinite();
  if (p.tracking_time < 0) tt.FailGot("must be >= 0 s (0: automatic)");
}

void EmitController(YAML::Emitter& e, const PidSpec& p, const Scenario&) {
  auto loop = [&](const char* key, const PidLoopSpec& L, bool full, bool outer) {
    if (!L.enabled) return;
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "output" << YAML::Value << L.output;
    if (!outer) e << YAML::Key << "input" << YAML::Value << L.input;
    e << YAML::Key << "kp" << YAML::Value << Num(L.kp);
    if (full) {
      e << YAML::Key << "ki" << YAML::Value << Num(L.ki) << YAML::Key << "kd" << YAML::Value << Num(L.kd);
      e << YAML::Key << "tf" << YAML::Value << Num(L.tf);
      if (outer) e << YAML::Key << "limit" << YAML::Value << Num(L.limit);
    } else {
      e << YAML::Key << "washout" << YAML::Value << Num(L.washout);
    }
    e << YAML::EndMap;
  };
  loop("outer", p.outer, true, true);
  loop("inner", p.inner, true, false);
  loop("yaw_damper", p.yaw_damper, false, false);
  EmitInputLimits(e, p.u_min, p.u_max);
  e << YAML::Key << "anti_windup" << YAML::Value << p.anti_windup;
  e << YAML::Key << "tracking_time" << YAML::Value << Num(p.tracking_time);
  e << YAML::Key << "discretisation" << YAML::Value << p.discretisation;
}

}  // namespace detail

control::PidSettings BuildPidSettings(const Scenario& s) {
  const auto* spec = std::get_if<PidSpec>(&s.controller);
  if (!spec) throw InvalidArgument("the scenario's controller is not of type pid");
  const auto& p = *spec;
  control::PidSettings c;
  c.sample_period = s.simulation.sample_time;
  c.num_inputs = static_cast<int>(s.plant.inputs.size());
  c.num_outputs = static_cast<int>(s.plant.outputs.size());
  auto loop = [&](const PidLoopSpec& L) {
    control::PidLoop o;
    o.enabled = L.enabled;
    if (!L.enabled) return o;
    o.output = detail::SignalIndex(s.plant.outputs, L.output);
    if (!L.input.empty()) o.input = detail::SignalIndex(s.plant.inputs, L.input);
    o.kp = L.kp;
    o.ki = L.ki;
    o.kd = L.kd;
    o.tf = L.tf;
    o.washout = L.washout;
    o.limit = L.limit;
    return o;
  };
  c.outer = loop(p.outer);
  c.inner = loop(p.inner);
  c.yaw_damper = loop(p.yaw_damper);
  detail::InputLimitVectors(s, p.u_min, p.u_max, c.u_min, c.u_max);
  c.anti_windup = p.anti_windup == "none"               ? control::AntiWindup::kNone
                  : p.anti_windup == "back_calculation" ? control::AntiWindup::kBackCalculation
                                                        : control::AntiWindup::kClamping;
  c.tracking_time = p.tracking_time;
  c.discretisation = p.discretisation == "backward_euler" ? control::PidDiscretisation::kBackwardEuler
                                                          : control::PidDiscretisation::kTustin;
  c.initial_input = s.plant.initial_input;
  return c;
}

BuiltController BuildController(const PidSpec&, const Scenario& s) {
  return {std::make_unique<control::PidController>(BuildPidSettings(s)), {}};
}

// The input limits of pid are a saturation, not predicted constraints; there is no QP.
const SignalLimitsMap* EnforcedLimits(const PidSpec&) { return nullptr; }
control::QpFallback FallbackPolicy(const PidSpec&) { return QpSpec{}.fallback; }
std::vector<std::string> DesignSummary(const PidSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
