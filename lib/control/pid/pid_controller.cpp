#include "control/pid/pid_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/constants.hpp"
#include "core/error.hpp"

namespace uavmpc::control {
namespace {

struct Term {
  double v = 0.0, I = 0.0, D = 0.0;
};

/// One PID update (see the header); returns v and the new I, D before anti-windup.
Term PidTerm(const PidLoop& L, double e, double e_prev, double y, double y_prev, double I_prev, double D_prev,
             double dt, PidDiscretisation disc) {
  Term t;
  if (disc == PidDiscretisation::kTustin) {
    t.I = I_prev + L.ki * dt * 0.5 * (e + e_prev);
    t.D = L.kd == 0.0 ? 0.0 : ((2 * L.tf - dt) * D_prev - 2 * L.kd * (y - y_prev)) / (2 * L.tf + dt);
  } else {
    t.I = I_prev + L.ki * dt * e;
    t.D = L.kd == 0.0 ? 0.0 : (L.tf * D_prev - L.kd * (y - y_prev)) / (L.tf + dt);
  }
  if (L.ki == 0.0) t.I = 0.0;  // no integral term: no state (no spurious pole at z = 1)
  t.v = L.kp * e + t.I + t.D;
  return t;
}

/// Saturation with anti-windup on the term; returns u.
double Limit(const PidLoop& L, Term& t, double I_prev, double e, double lo, double hi, AntiWindup aw, double Tt,
             double dt, bool saturate) {
  if (!saturate) return t.v;
  const double u = std::clamp(t.v, lo, hi);
  if (u != t.v) {
    if (aw == AntiWindup::kClamping) {
      // Undo the integration if the error drives the output further into the limit.
      if ((t.v > hi && L.ki * e > 0) || (t.v < lo && L.ki * e < 0)) t.I = I_prev;
    } else if (aw == AntiWindup::kBackCalculation) {
      t.I += dt / Tt * (u - t.v);
    }
  }
  return u;
}

double TrackingTime(const PidSettings& s, const PidLoop& L) {
  if (s.tracking_time > 0) return s.tracking_time;
  if (L.kp != 0.0 && L.ki != 0.0) return std::abs(L.kp / L.ki);
  return s.sample_period;
}

}  // namespace

PidController::PidController(PidSettings settings) : s_(std::move(settings)) {
  const int m = s_.num_inputs, q = s_.num_outputs;
  UAVMPC_DEMAND(std::isfinite(s_.sample_period) && s_.sample_period > 0, "the sample period must be > 0");
  UAVMPC_DEMAND(m >= 1 && q >= 1, "the PID needs inputs and outputs");
  UAVMPC_DEMAND(
      s_.inner.enabled && s_.inner.input >= 0 && s_.inner.input < m && s_.inner.output >= 0 && s_.inner.output < q,
      "the inner loop needs an output and an input");
  if (s_.outer.enabled) UAVMPC_DEMAND(s_.outer.output >= 0 && s_.outer.output < q, "the outer loop needs an output");
  if (s_.yaw_damper.enabled)
    UAVMPC_DEMAND(s_.yaw_damper.output >= 0 && s_.yaw_damper.output < q && s_.yaw_damper.input >= 0 &&
                      s_.yaw_damper.input < m && s_.yaw_damper.input != s_.inner.input,
                  "the yaw damper needs an output and an input other than the inner loop's");
  for (const PidLoop* L : {&s_.outer, &s_.inner})
    if (L->enabled && L->kd != 0.0 && s_.discretisation == PidDiscretisation::kTustin)
      UAVMPC_DEMAND(L->tf > 0, "a derivative term needs tf > 0 with Tustin");
  if (s_.u_min.size() == 0) s_.u_min = Vector::Constant(m, -kInf);
  if (s_.u_max.size() == 0) s_.u_max = Vector::Constant(m, kInf);
  UAVMPC_DEMAND(s_.u_min.size() == m && s_.u_max.size() == m && (s_.u_min.array() <= s_.u_max.array()).all(),
                "input limits: one min <= max per input");
  if (s_.initial_input.size() == 0) s_.initial_input = Vector::Zero(m);
  UAVMPC_DEMAND(s_.initial_input.size() == m, "initial_input needs one entry per input");
  if (!s_.outer.enabled || s_.outer.limit <= 0) s_.outer.limit = kInf;
  xi_ = Vector::Zero(kStates);
  xi_next_ = xi_;
  u_ = s_.initial_input;
}

void PidController::Map(const Vector& xi, const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Vector>& r,
                        bool saturate, bool init, Vector& xn, Vector& u) const {
  const double dt = s_.sample_period;
  xn.setZero();  // states of disabled loops stay 0 (no spurious poles at z = 1)
  u = s_.initial_input;
  if (!saturate) u.setZero();  // the linear part only
  // Outer loop: bank angle → rate command.
  double setpoint;
  if (s_.outer.enabled) {
    const auto& L = s_.outer;
    const double yo = y(L.output), e = r(L.output) - yo;
    const double e_prev = init ? e : xi(3), y_prev = init ? yo : xi(2);
    Term t = PidTerm(L, e, e_prev, yo, y_prev, xi(0), xi(1), dt, s_.discretisation);
    setpoint = Limit(L, t, xi(0), e, -L.limit, L.limit, s_.anti_windup, TrackingTime(s_, L), dt, saturate);
    xn(0) = t.I;
    xn(1) = t.D;
    xn(2) = yo;
    xn(3) = e;
  } else {
    setpoint = r(s_.inner.output);
  }
  {
    const auto& L = s_.inner;
    const double yi = y(L.output), e = setpoint - yi;
    const double e_prev = init ? e : xi(7), y_prev = init ? yi : xi(6);
    Term t = PidTerm(L, e, e_prev, yi, y_prev, xi(4), xi(5), dt, s_.discretisation);
    u(L.input) =
        Limit(L, t, xi(4), e, s_.u_min(L.input), s_.u_max(L.input), s_.anti_windup, TrackingTime(s_, L), dt, saturate);
    xn(4) = t.I;
    xn(5) = t.D;
    xn(6) = yi;
    xn(7) = e;
  }
  if (s_.yaw_damper.enabled) {
    const auto& L = s_.yaw_damper;
    const double x = -y(L.output), x_prev = init ? x : -xi(9), tw = L.washout;
    double w;
    if (tw == 0.0)
      w = x;
    else if (s_.discretisation == PidDiscretisation::kTustin)
      w = ((2 * tw - dt) * xi(8) + 2 * tw * (x - x_prev)) / (2 * tw + dt);
    else
      w = tw * (xi(8) + x - x_prev) / (tw + dt);
    const double v = L.kp * w;
    u(L.input) = saturate ? std::clamp(v, s_.u_min(L.input), s_.u_max(L.input)) : v;
    xn(8) = w;
    xn(9) = y(L.output);
  }
}

const Vector& PidController::Step(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Matrix>& r,
                                  const Eigen::Ref<const Vector>&) {
  Map(xi_, y, r.col(0), true, first_, xi_next_, u_);
  xi_.swap(xi_next_);
  first_ = false;
  info_ = StepInfo{};
  return u_;
}

std::optional<LinearControllerModel> PidController::Linearize() const {
  const int m = s_.num_inputs, q = s_.num_outputs, nx = kStates;
  LinearControllerModel lc;
  lc.sample_period = s_.sample_period;
  lc.A.resize(nx, nx);
  lc.By.resize(nx, q);
  lc.Br.resize(nx, q);
  lc.C.resize(m, nx);
  lc.Dy.resize(m, q);
  lc.Dr.resize(m, q);
  Vector xi = Vector::Zero(nx), y = Vector::Zero(q), r = Vector::Zero(q), xn(nx), u(m);
  // The map is linear without limits (the initial input is dropped there): probe unit vectors.
  for (int j = 0; j < nx; ++j) {
    xi.setZero();
    xi(j) = 1.0;
    Map(xi, y, r, false, false, xn, u);
    lc.A.col(j) = xn;
    lc.C.col(j) = u;
  }
  xi.setZero();
  for (int j = 0; j < q; ++j) {
    y.setZero();
    y(j) = 1.0;
    Map(xi, y, r, false, false, xn, u);
    lc.By.col(j) = xn;
    lc.Dy.col(j) = u;
  }
  y.setZero();
  for (int j = 0; j < q; ++j) {
    r.setZero();
    r(j) = 1.0;
    Map(xi, y, r, false, false, xn, u);
    lc.Br.col(j) = xn;
    lc.Dr.col(j) = u;
  }
  return lc;
}

}  // namespace uavmpc::control
