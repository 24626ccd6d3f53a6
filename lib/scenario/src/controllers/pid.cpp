// The row of `controller.type: pid` (controllers/pid.hpp): its keys (the schema), checks and design.
#include "scenario/controllers/pid.hpp"

#include <algorithm>
#include <cmath>

#include "control/pid/pid_controller.hpp"
#include "controllers/context.hpp"
#include "core/error.hpp"
#include "loader_detail.hpp"
#include "scenario/build.hpp"

namespace uavmpc::scenario {
namespace {
using schema::Archive;
using schema::Node;

enum class LoopKind {
  kOuter,      ///< output, kp, ki, kd, tf, limit
  kInner,      ///< output, input, kp, ki, kd, tf
  kYawDamper,  ///< output, input, kp, washout
};

/// The keys of one loop.
void Serialize(Archive& a, PidLoopSpec& L, LoopKind kind, const PidSpec& p, const ControllerContext& c) {
  using namespace schema;
  const bool full = kind != LoopKind::kYawDamper, has_input = kind != LoopKind::kOuter;
  const Node loop = a.node();
  a.Visit(String("output", &L.output)
              .Required()
              .Check(NameIn(c.outs, "output"))
              .Doc(kind == LoopKind::kOuter ? "the bank output" : "the measured output"));
  if (has_input) a.Visit(String("input", &L.input).Required().Check(NameIn(c.ins, "input")).Doc("the input it drives"));
  a.Visit(Double("kp", &L.kp)
              .AllowInf()
              .Check([](const double& v) { return std::isfinite(v); }, "must be finite")
              .Doc("proportional gain (signed: a positive aileron rolls left in eq. 48, so the rate loop's gains "
                   "are negative)"));
  if (!full) {
    a.Visit(Double("washout", &L.washout)
                .AllowInf()
                .Check([](const double& v) { return v >= 0 && std::isfinite(v); },
                       "the washout time constant must be >= 0 s")
                .Doc("τ_w [s]: input = kp·w, w = τ_w s/(τ_w s + 1) applied to −y (0: w = −y)"));
    return;
  }
  a.Visit(Double("ki", &L.ki).AllowInf().Doc("integral gain"));
  a.Visit(Double("kd", &L.kd).AllowInf().Doc("derivative gain, on y alone: −kd s/(tf s + 1)"));
  a.Visit(Double("tf", &L.tf)
              .AllowInf()
              .Then([&L, &p, loop](const Node& tf) {
                if (!std::isfinite(L.kp) || !std::isfinite(L.ki) || !std::isfinite(L.kd))
                  loop.Fail("kp, ki, kd must be finite");
                if (!(L.tf >= 0) || !std::isfinite(L.tf))
                  tf.FailGot("the derivative filter time constant must be >= 0 s");
                if (L.kd != 0 && L.tf == 0 && p.discretisation == "tustin")
                  loop["kd"].Fail(
                      "a derivative term needs a filter time constant tf > 0 with the Tustin discretisation");
              })
              .Doc("derivative filter time constant [s] ≥ 0 (> 0 for a derivative term with Tustin)"));
  if (!has_input)
    a.Visit(Double("limit", &L.limit)
                .AllowInf()
                .Positive("must be > 0 (|rate command|)")
                .Doc("its output (the inner loop's set-point, a rate command) limited to ±limit [unit of the inner "
                     "output]"));
}
}  // namespace

void Serialize(Archive& a, PidSpec& p, const ControllerContext& c) {
  using namespace schema;
  if (a.parsing()) RejectDeadTimeAndFeedForward(c, "pid");  // (both passes: a pure check)
  a.Visit(Map("outer", [&](Archive& b) { Serialize(b, p.outer, LoopKind::kOuter, p, c); })
              .Optional(&p.outer.enabled)
              .Flow());
  a.Visit(Map("inner",
              [&](Archive& b) {
                if (b.parsing()) p.inner.enabled = true;
                Serialize(b, p.inner, LoopKind::kInner, p, c);
              })
              .Required()
              .Flow()
              .EmitIf(p.inner.enabled));
  a.Visit(Map("yaw_damper", [&](Archive& b) { Serialize(b, p.yaw_damper, LoopKind::kYawDamper, p, c); })
              .Optional(&p.yaw_damper.enabled)
              .Flow()
              .Then([&p](const Node& yaw) {
                if (p.yaw_damper.enabled && p.yaw_damper.input == p.inner.input)
                  yaw["input"].Fail("must differ from the inner loop's input '" + p.inner.input + "'");
              }));
  a.Visit(InputConstraints(&p.u_min, &p.u_max, c, "`min`, `max` on the inputs (saturation)"));
  a.Visit(String("anti_windup", &p.anti_windup)
              .OneOf({"clamping", "back_calculation", "none"}, "must be 'clamping', 'back_calculation' or 'none'")
              .Doc("`clamping` (conditional integration: the update is undone while the output is saturated and the "
                   "error pushes further), `back_calculation` (I += (Δt/T_t)(u − v)) or `none`; applies to the input "
                   "limits and the outer `limit`"));
  a.Visit(Double("tracking_time", &p.tracking_time)
              .AtLeast(0.0, "must be >= 0 s (0: automatic)")
              .Doc("back-calculation T_t [s]; 0: |kp/ki| of the loop (Δt if either is 0)"));
  a.Visit(String("discretisation", &p.discretisation)
              .OneOf({"tustin", "backward_euler"}, "must be 'tustin' or 'backward_euler'")
              .ParseFirst()  // the loops' derivative check depends on it
              .Doc("`tustin` or `backward_euler`"));
}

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
  return {std::make_unique<control::PidController>(BuildPidSettings(s)), {}, {}};
}

// The input limits of pid are a saturation, not predicted constraints; there is no QP.
const SignalLimitsMap* EnforcedLimits(const PidSpec&) { return nullptr; }
control::QpFallback FallbackPolicy(const PidSpec&) { return QpSpec{}.fallback; }
std::vector<std::string> DesignSummary(const PidSpec&, const control::Controller&) { return {}; }

}  // namespace uavmpc::scenario
