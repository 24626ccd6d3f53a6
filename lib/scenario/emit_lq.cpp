// --print-config of the lqr / rhlq / pid controllers and of the estimator: block.
#include <fmt/format.h>

#include <cmath>

#include "scenario/loader_detail.hpp"

namespace uavmpc::scenario::detail {
namespace {

std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{}", v);
}

void Square(YAML::Emitter& e, const Matrix& m) {
  if (m.isDiagonal(0.0)) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index i = 0; i < m.rows(); ++i) e << Num(m(i, i));
    e << YAML::EndSeq;
    return;
  }
  e << YAML::BeginSeq;
  for (Index r = 0; r < m.rows(); ++r) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index c = 0; c < m.cols(); ++c) e << Num(m(r, c));
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}

void PerName(YAML::Emitter& e, const char* key, const std::map<std::string, double>& map) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, v] : map) e << YAML::Key << k << YAML::Value << Num(v);
  e << YAML::EndMap;
}

void Names(YAML::Emitter& e, const char* key, const std::vector<std::string>& v) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& x : v) e << x;
  e << YAML::EndSeq;
}

void InputLimits(YAML::Emitter& e, const std::map<std::string, double>& lo, const std::map<std::string, double>& hi) {
  e << YAML::Key << "constraints" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : lo)
    e << YAML::Key << k << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value << Num(v)
      << YAML::Key << "max" << YAML::Value << Num(hi.at(k)) << YAML::EndMap;
  e << YAML::EndMap;
}

}  // namespace

void EmitLq(YAML::Emitter& e, const Scenario& s) {
  const auto& l = s.controller.lq;
  const bool rhlq = s.controller.type == "rhlq";
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << s.controller.type;
  if (!rhlq) e << YAML::Key << "design" << YAML::Value << l.design;
  Names(e, "tracked_outputs", l.tracked_outputs);
  e << YAML::Key << "integral_action" << YAML::Value << l.integral_action;
  e << YAML::Key << "reference_feedforward" << YAML::Value << l.reference_feedforward;
  if (l.state_weight.size()) {
    e << YAML::Key << "state_weight" << YAML::Value;
    Square(e, l.state_weight);
  }
  PerName(e, "output_weight", l.output_weight);
  PerName(e, "integral_weight", l.integral_weight);
  PerName(e, "input_weight", l.input_weight);
  InputLimits(e, l.u_min, l.u_max);
  if (rhlq) {
    e << YAML::Key << "horizon" << YAML::Value << Num(l.horizon);
    e << YAML::Key << "mode" << YAML::Value << l.mode;
    if (l.terminal_weight.size()) {
      e << YAML::Key << "terminal_weight" << YAML::Value;
      Square(e, l.terminal_weight);
    }
  }
  e << YAML::EndMap;
}

void EmitPid(YAML::Emitter& e, const Scenario& s) {
  const auto& p = s.controller.pid;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << "pid";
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
  InputLimits(e, p.u_min, p.u_max);
  e << YAML::Key << "anti_windup" << YAML::Value << p.anti_windup;
  e << YAML::Key << "tracking_time" << YAML::Value << Num(p.tracking_time);
  e << YAML::Key << "discretisation" << YAML::Value << p.discretisation;
  e << YAML::EndMap;
}

void EmitEstimator(YAML::Emitter& e, const Scenario& s) {
  const auto& est = s.estimator;
  if (!est.enabled) return;
  e << YAML::Key << "estimator" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "type" << YAML::Value << est.type;
  e << YAML::Key << "mode" << YAML::Value << est.mode;
  Names(e, "measured", est.measured);
  e << YAML::Key << "process_noise" << YAML::Value;
  Square(e, est.process_noise);
  e << YAML::Key << "measurement_noise" << YAML::Value;
  Square(e, est.measurement_noise);
  e << YAML::Key << "output_disturbance" << YAML::Value << est.output_disturbance;
  if (est.output_disturbance) PerName(e, "disturbance_noise", est.disturbance_noise);
  e << YAML::Key << "initial_estimate" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (Index i = 0; i < est.initial_estimate.size(); ++i) e << Num(est.initial_estimate(i));
  e << YAML::EndSeq;
  if (est.initial_covariance.size()) {
    e << YAML::Key << "initial_covariance" << YAML::Value;
    Square(e, est.initial_covariance);
  }
  e << YAML::EndMap;
}

}  // namespace uavmpc::scenario::detail
