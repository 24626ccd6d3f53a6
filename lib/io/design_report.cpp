#include "io/design_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <nlohmann/json.hpp>
#include <variant>

#include "control/dmc/dmc_controller.hpp"
#include "control/laguerre/laguerre_controller.hpp"
#include "control/laguerre/laguerre_report.hpp"
#include "control/lq/lq_controller.hpp"
#include "control/mpc/discrete_mpc_report.hpp"
#include "control/pid/pid_controller.hpp"
#include "core/error.hpp"
#include "core/linalg.hpp"
#include "estimation/kalman_bucy.hpp"
#include "estimation/kalman_filter.hpp"
#include "estimation/riccati.hpp"
#include "io/src/report_json.hpp"
#include "mission/path_mpc_loop.hpp"

namespace uavmpc::io {
namespace {
using nlohmann::json;

json Rows(const Matrix& m) { return MatrixRows(m); }
json Eigs(const std::vector<std::complex<double>>& v) {
  json a = json::array();
  for (const auto& z : v) a.push_back({z.real(), z.imag()});
  return a;
}
std::string Complex(std::complex<double> z) {
  if (z.imag() == 0.0) return fmt::format("{:.6g}", z.real());
  return fmt::format("{:.6g} {} {:.6g}j", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}
void PrintMatrix(std::FILE* print, const char* title, const Matrix& m) {
  fmt::print(print, "{}\n", title);
  for (Index r = 0; r < m.rows(); ++r) {
    fmt::print(print, "  ");
    for (Index c = 0; c < m.cols(); ++c) fmt::print(print, " {:>12.6g}", m(r, c));
    fmt::print(print, "\n");
  }
}

json LaguerreReport(const scenario::Scenario& s, const control::LaguerreController& c, std::FILE* print) {
  const auto& d = c.design();
  const auto rep = control::laguerre::ReviewDesign(c);
  json j;
  j["type"] = "laguerre";
  std::vector<std::string> states;
  for (const auto& x : s.plant.states) states.push_back("d" + x.name + "/dt");
  for (const auto& y : s.plant.outputs) states.push_back(y.name);
  j["state_order"] = states;
  j["gain"] = Rows(rep.K);
  j["lqr_gain"] = rep.K_lqr.size() ? Rows(rep.K_lqr) : json(nullptr);
  j["gain_distance_to_lqr"] = std::isfinite(rep.lqr_distance) ? json(rep.lqr_distance) : json(nullptr);
  j["omega_condition"] = rep.omega_condition;
  j["quadrature_nodes"] = d.quadrature_nodes;
  j["laguerre"] = json::array();
  for (std::size_t k = 0; k < d.basis.size(); ++k)
    j["laguerre"].push_back(
        {{"input", s.plant.inputs[k].name}, {"pole", d.basis[k].pole}, {"terms", d.basis[k].terms}});
  j["horizon"] = d.horizon;
  j["alpha"] = d.alpha;
  j["beta"] = d.beta;
  j["constraint_rows"] = c.num_constraint_rows();
  j["state"] = c.settings().observer ? "observer" : "measured";
  if (c.observer_gain().size()) j["observer_gain"] = Rows(c.observer_gain());
  json out;
  out["controller"] = j;
  out["closed_loop"] = {{"eigenvalues", Eigs(rep.closed_loop)}};
  if (!rep.observer.empty()) out["observer"] = {{"eigenvalues", Eigs(rep.observer)}};
  out["warnings"] = rep.warnings;
  if (print) {
    fmt::print(print, "{}: Laguerre MPC (continuous time), Tp = {} s, alpha = {}, beta = {}, state {}\n", s.name,
               d.horizon, d.alpha, d.beta, c.settings().observer ? "from the Kalman observer" : "measured");
    for (std::size_t k = 0; k < d.basis.size(); ++k)
      fmt::print(print, "  input {}: pole p = {}, N = {} terms\n", s.plant.inputs[k].name, d.basis[k].pole,
                 d.basis[k].terms);
    fmt::print(print, "  state order [{}]\n", fmt::join(states, ", "));
    PrintMatrix(print, "gain K_mpc (du/dt = -K (x - x_s)):", rep.K);
    if (rep.K_lqr.size()) {
      PrintMatrix(print, "LQR gain for the same Q, R:", rep.K_lqr);
      fmt::print(print, "  ||K_mpc - K_lqr|| / ||K_lqr|| = {:.4g}\n", rep.lqr_distance);
    }
    fmt::print(print, "cond(Omega) = {:.4g} ({} quadrature nodes), constraint rows {}\n", rep.omega_condition,
               d.quadrature_nodes, c.num_constraint_rows());
    fmt::print(print, "nominal closed-loop eigenvalues eig(A - B K):\n");
    for (const auto& z : rep.closed_loop) fmt::print(print, "  {}\n", Complex(z));
    if (!rep.observer.empty()) {
      PrintMatrix(print, "observer gain K_ob:", c.observer_gain());
      fmt::print(print, "observer eigenvalues eig(A - K_ob C):\n");
      for (const auto& z : rep.observer) fmt::print(print, "  {}\n", Complex(z));
    }
    for (const auto& w : rep.warnings) fmt::print(print, "warning: {}\n", w);
  }
  return out;
}

json SampledEigs(const std::vector<std::complex<double>>& z, double dt) {
  json a = json::array();
  for (const auto& v : z) {
    const auto sv = std::log(v) / dt;
    a.push_back({{"z", {v.real(), v.imag()}}, {"s", {sv.real(), sv.imag()}}, {"abs_z", std::abs(v)}});
  }
  return a;
}

/// LQR / RHLQ report: gains, sampled closed-loop eigenvalues, Riccati checks, F(0; T_p) → K_lqr.
json LqReport(const scenario::Scenario& s, const control::LqController& c, std::FILE* print) {
  const auto& st = c.settings();
  const auto& t = st.model;
  json j;
  j["type"] = st.kind;
  std::vector<std::string> order;
  for (const auto& x : s.plant.states) order.push_back(x.name);
  for (int i = 0; i < t.nt; ++i)
    order.push_back("z_" + s.plant.outputs[static_cast<std::size_t>(t.tracked[static_cast<std::size_t>(i)])].name);
  std::vector<std::string> tracked;
  for (int o : t.tracked) tracked.push_back(s.plant.outputs[static_cast<std::size_t>(o)].name);
  j["state_order"] = order;
  j["tracked_outputs"] = tracked;
  j["gain"] = Rows(st.K);
  j["feedforward"] = {{"Nx", Rows(t.Nx)}, {"Nu", Rows(t.Nu)}};
  j["Q"] = Rows(st.Q);
  j["R"] = Rows(st.R);
  const auto cl = control::lq::Eigenvalues(t.Phi - t.Gamma * st.K);
  // The continuous LQR for the same Q, R (CARE), the limit of F(0; T_p).
  const auto care = estimation::SolveCare(t.A, t.B, st.Q, st.R);
  // The model the gain acts on, as c2d gives it: the augmented [x; z] sampled at Δt.
  j["discrete_model"] = {{"sample_time", t.dt}, {"Phi", Rows(t.Phi)}, {"Gamma", Rows(t.Gamma)}};
  j["lqr_continuous_gain"] = Rows(care.K);
  j["lqr_continuous_residual"] = care.residual;  // of the CARE of (A_a, B_a, Q, R), the limit
  std::vector<double> horizons{0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20};
  if (st.kind == "rhlq") {
    horizons.push_back(st.horizon);
    std::sort(horizons.begin(), horizons.end());
    horizons.erase(std::unique(horizons.begin(), horizons.end()), horizons.end());
  }
  const Matrix S = st.S.size() ? st.S : Matrix::Zero(t.na(), t.na());
  const auto err = control::lq::GainConvergence(t, st.Q, st.R, S, horizons, care.K);
  json table = json::array();
  for (std::size_t i = 0; i < horizons.size(); ++i) table.push_back({{"horizon", horizons[i]}, {"gain_error", err[i]}});
  j["rhlq_gain_convergence"] = table;
  if (st.kind == "lqr") {
    j["design"] = st.discrete ? "discrete (DARE on the ZOH model)" : "continuous (CARE), applied sampled";
    j["riccati_equation"] = st.discrete ? "DARE" : "CARE";
    j["riccati_solution"] = Rows(st.riccati_solution);  // P with K = (R + ΓᵀPΓ)⁻¹ΓᵀPΦ, or R⁻¹BᵀP
    j["riccati_residual"] = st.riccati_residual;
    j[st.discrete ? "dare_residual" : "care_residual"] = st.riccati_residual;  // named after what was solved
  } else {
    j["mode"] = st.finite_horizon ? "finite_horizon" : "receding";
    j["horizon"] = st.horizon;
    j["terminal_weight"] = Rows(S);
    j["riccati_ode"] = {
        {"method", "adams"}, {"steps", st.riccati_stats.steps}, {"rhs_evaluations", st.riccati_stats.rhs_evaluations}};
    j["gain_distance_to_lqr"] = linalg::Norm2(st.K - care.K);
    if (st.finite_horizon) j["time_varying_gains"] = static_cast<int>(st.K_t.size());
  }
  json out;
  out["controller"] = j;
  out["closed_loop"] = {{"eigenvalues", Eigs(cl)}, {"sampled", SampledEigs(cl, t.dt)}};
  out["warnings"] = json::array();
  bool stable = true;
  for (const auto& z : cl) stable = stable && std::abs(z) < 1.0;
  if (!stable) out["warnings"].push_back("the nominal sampled closed loop is unstable (|z| >= 1)");
  if (print) {
    fmt::print(print, "{}: {} with integral action on [{}], dt = {} s\n", s.name,
               st.kind == "lqr"
                   ? (st.discrete ? "discrete LQR (DARE)" : "continuous LQR (CARE), sampled")
                   : (st.finite_horizon ? "finite-horizon LQ (Riccati ODE)" : "receding-horizon LQ (Riccati ODE)"),
               fmt::join(tracked, ", "), t.dt);
    fmt::print(print, "  state order [{}]\n", fmt::join(order, ", "));
    PrintMatrix(print, "gain K (u = N_u r - K_x (x - N_x r) - K_z z):", st.K);
    PrintMatrix(print, "feed-forward N_u:", t.Nu);
    if (st.kind == "lqr")
      fmt::print(print, "Riccati residual {:.3g}\n", st.riccati_residual);
    else
      fmt::print(print, "T_p = {} s, mode {}, Riccati ODE by CVODE (Adams): {} steps, {} right-hand sides\n",
                 st.horizon, st.finite_horizon ? "finite_horizon" : "receding", st.riccati_stats.steps,
                 st.riccati_stats.rhs_evaluations);
    PrintMatrix(print, "continuous LQR gain K_lqr (CARE, same Q, R):", care.K);
    fmt::print(print, "CARE residual {:.3g}\n", care.residual);
    fmt::print(print, "||F(0; T_p) - K_lqr||_2 (S = {}):\n", st.S.norm() > 0 ? "terminal_weight" : "0");
    for (std::size_t i = 0; i < horizons.size(); ++i)
      fmt::print(print, "  T_p = {:>6} s   {:.6g}\n", horizons[i], err[i]);
    fmt::print(print, "nominal sampled closed-loop eigenvalues eig(Phi_a - Gamma_a K) (z; s = ln z / dt):\n");
    for (const auto& z : cl) fmt::print(print, "  {:<28} {}\n", Complex(z), Complex(std::log(z) / t.dt));
    for (const auto& w : out["warnings"]) fmt::print(print, "warning: {}\n", w.get<std::string>());
  }
  return out;
}

json MpcReport(const scenario::Scenario& s, const control::DiscreteMpcController& c, std::FILE* print) {
  const auto& d = c.design();
  const auto rep = control::mpc::ReviewDesign(c);
  json j;
  j["type"] = "mpc";
  j["moves"] = d.laguerre ? "laguerre" : d.blocked ? "blocked" : "classical";
  std::vector<std::string> states;
  for (const auto& x : s.plant.states) states.push_back("delta_" + x.name);
  for (const auto& y : s.plant.outputs) states.push_back(y.name);
  j["state_order"] = states;
  j["prediction_horizon"] = d.Np;
  if (!d.laguerre) j["control_horizon"] = d.Nc;  // free moves per input
  if (d.blocked) {
    j["move_blocks"] = d.move_blocks;    // kept blocks, the last one extended/truncated to Np
    j["move_samples"] = d.move_samples;  // the samples of the free moves
  }
  j["qp_variables"] = c.num_variables();
  j["constraint_rows"] = c.num_constraint_rows();
  j["exponential_weight"] = d.alpha;
  j["gain"] = Rows(rep.K);
  j["reference_gain"] = Rows(rep.K_r0);
  j["lqr_gain"] = rep.K_lqr.size() ? Rows(rep.K_lqr) : json(nullptr);
  j["gain_distance_to_lqr"] = std::isfinite(rep.lqr_distance) ? json(rep.lqr_distance) : json(nullptr);
  j["hessian_condition"] = rep.hessian_condition;
  // The plant model the design predicts with, as c2d gives it (before the Δx/y augmentation).
  const auto& zoh = c.discrete_plant();
  j["discrete_model"] = {{"sample_time", zoh.time_step},
                         {"Phi", Rows(zoh.Phi)},
                         {"Gamma", Rows(zoh.Gamma)},
                         {"C", Rows(zoh.C)},
                         {"D", Rows(zoh.D)}};
  // The whole plan z = H⁻¹(G_r0 r − G_x x) (the Nc free moves, or the Laguerre coefficients η),
  // and the condensed cost in Wang's notation: ΦᵀQ̄Φ = H − R_z, ΦᵀQ̄F = G_x, ΦᵀQ̄R̄_s = G_r0 (his
  // ΦᵀΦ and ΦᵀF for unit output weights; of the α-scaled problem when exponential_weight > 1).
  const Eigen::LDLT<Matrix> H(d.H);
  j["move_plan"] = {{"variables", d.laguerre ? "laguerre_coefficients" : "moves"},
                    {"state_gain", Rows(-H.solve(d.Gx))},
                    {"reference_gain", Rows(H.solve(d.Gr0))}};
  Matrix phi_t_phi = d.H;
  phi_t_phi.diagonal() -= d.Rz;
  j["phi_t_phi"] = Rows(phi_t_phi);
  j["phi_t_f"] = Rows(d.Gx);
  j["phi_t_rs"] = Rows(d.Gr0);
  json out;
  out["controller"] = j;
  out["closed_loop"] = {{"eigenvalues", Eigs(rep.closed_loop)}, {"spectral_radius", rep.spectral_radius}};
  out["warnings"] = rep.warnings;
  if (print) {
    fmt::print(print, "{}: discrete state-space MPC (Wang ch. 1-4), {} moves, Np = {}", s.name,
               d.laguerre  ? "discrete Laguerre"
               : d.blocked ? "blocked"
                           : "classical",
               d.Np);
    if (!d.laguerre) fmt::print(print, ", Nc = {}", d.Nc);
    if (d.blocked)
      fmt::print(print, " (blocks [{}] over the horizon, moves at samples [{}])", fmt::join(d.move_blocks, ", "),
                 fmt::join(d.move_samples, ", "));
    fmt::print(print, ", alpha = {}, {} QP variable(s), {} constraint row(s)\n", d.alpha, c.num_variables(),
               c.num_constraint_rows());
    fmt::print(print, "  state order [{}]\n", fmt::join(states, ", "));
    PrintMatrix(print, "gain K_mpc (du = K_r r - K_mpc x):", rep.K);
    PrintMatrix(print, "reference gain K_r (r held over the horizon):", rep.K_r0);
    if (rep.K_lqr.size()) {
      PrintMatrix(print, "DLQR gain of the augmented model for the same Q, R:", rep.K_lqr);
      fmt::print(print, "  ||K_mpc - K_lqr|| / ||K_lqr|| = {:.4g}\n", rep.lqr_distance);
    }
    fmt::print(
        print,
        "cond(H) = {:.4g}\nnominal closed-loop eigenvalues eig(A - B K_mpc) (z-plane), spectral radius {:.6g}:\n",
        rep.hessian_condition, rep.spectral_radius);
    for (const auto& z : rep.closed_loop) fmt::print(print, "  {}\n", Complex(z));
    for (const auto& w : rep.warnings) fmt::print(print, "warning: {}\n", w);
  }
  return out;
}

json PidReport(const scenario::Scenario& s, const scenario::PidSpec& p, const control::PidController& c,
               std::FILE* print) {
  json j;
  j["type"] = "pid";
  auto loop = [&](const scenario::PidLoopSpec& L) {
    if (!L.enabled) return json(nullptr);
    return json{{"output", L.output},   {"input", L.input},
                {"kp", L.kp},           {"ki", L.ki},
                {"kd", L.kd},           {"tf", L.tf},
                {"washout", L.washout}, {"limit", std::isfinite(L.limit) ? json(L.limit) : json(nullptr)}};
  };
  j["outer"] = loop(p.outer);
  j["inner"] = loop(p.inner);
  j["yaw_damper"] = loop(p.yaw_damper);
  j["anti_windup"] = p.anti_windup;
  j["discretisation"] = p.discretisation;
  const auto lin = c.Linearize();
  j["controller_states"] = lin ? lin->A.rows() : 0;
  json out;
  out["controller"] = j;
  out["warnings"] = json::array();
  if (print) {
    fmt::print(print, "{}: PID bank/roll autopilot ({}, anti-windup {})\n", s.name, p.discretisation, p.anti_windup);
    if (p.outer.enabled)
      fmt::print(print, "  outer {}: kp {} ki {} kd {} tf {} limit {}\n", p.outer.output, p.outer.kp, p.outer.ki,
                 p.outer.kd, p.outer.tf, p.outer.limit);
    fmt::print(print, "  inner {} -> {}: kp {} ki {} kd {} tf {}\n", p.inner.output, p.inner.input, p.inner.kp,
               p.inner.ki, p.inner.kd, p.inner.tf);
    if (p.yaw_damper.enabled)
      fmt::print(print, "  yaw damper {} -> {}: kp {} washout {} s\n", p.yaw_damper.output, p.yaw_damper.input,
                 p.yaw_damper.kp, p.yaw_damper.washout);
    fmt::print(print, "  (margins and closed-loop poles: uavmpc analyze)\n");
  }
  return out;
}

/// The Kalman filter of the scenario's estimator: block.
json PathMpcReport(const scenario::Scenario& s, const scenario::PathMpcSpec& p,
                   const mission::PathMpcLoopController& loop, std::FILE* print) {
  const control::PathMpcController& c = loop.path_mpc();
  json j;
  j["type"] = "path_mpc";
  j["prediction_horizon"] = p.prediction_horizon;
  j["sample_time"] = s.simulation.sample_time;
  j["airspeed"] = s.flight_mission.airspeed;
  json designs = json::array();
  for (int d = 0; d < c.num_designs(); ++d) {
    const double kappa = c.design_curvature(d);
    designs.push_back({{"curvature", kappa}, {"radius", kappa > 0 ? json(1.0 / kappa) : json(nullptr)}});
  }
  j["designs"] = designs;
  j["variables"] = c.num_variables();
  j["constraint_rows"] = c.num_constraint_rows();
  j["keep_out_samples"] = c.keep_out_samples();
  j["regions"] = s.flight_mission.obstacles.size() + s.flight_mission.intruders.size();
  json out;
  out["controller"] = j;
  out["warnings"] = json::array();
  if (print) {
    fmt::print(print, "{}: MPC path follower, Np = {} ({} s ahead at V = {} m/s)\n", s.name, p.prediction_horizon,
               p.prediction_horizon * s.simulation.sample_time, s.flight_mission.airspeed);
    for (const auto& line : scenario::ControllerDesignSummary(s.controller, loop)) fmt::print(print, "  {}\n", line);
    fmt::print(print, "  keep-out regions: {} obstacle(s), {} intruder(s)\n", s.flight_mission.obstacles.size(),
               s.flight_mission.intruders.size());
  }
  return out;
}

/// The Kalman–Bucy observer: L, the CARE's P and residual, the error dynamics e^{(A − LC)Δt}.
json KalmanBucyReport(const scenario::Scenario& s, const estimation::KalmanBucyObserver& k, std::FILE* print) {
  const Index n = k.num_states();
  const auto eig = control::lq::Eigenvalues(k.Phi());
  json j;
  j["type"] = "kalman_bucy";
  j["measured"] = s.estimator.measured;
  j["output_disturbance"] = s.estimator.output_disturbance;
  j["gain"] = Rows(k.gain());
  j["care_residual"] = k.care_residual();
  j["covariance"] = Rows(k.covariance());
  json sd = json::object();
  for (Index i = 0; i < n; ++i) sd[s.plant.states[static_cast<std::size_t>(i)].name] = std::sqrt(k.covariance()(i, i));
  j["std"] = sd;
  j["error_eigenvalues"] = SampledEigs(eig, s.simulation.sample_time);
  if (print) {
    fmt::print(print, "estimator: Kalman-Bucy observer on [{}]{}; CARE residual {:.3g}\n",
               fmt::join(s.estimator.measured, ", "), s.estimator.output_disturbance ? " with output disturbances" : "",
               k.care_residual());
    PrintMatrix(print, "observer gain L (dx/dt = A x + B u + L (y - C x - D u)):", k.gain());
    fmt::print(print, "steady-state standard deviations sqrt(diag P):");
    for (Index i = 0; i < n; ++i)
      fmt::print(print, " {} {:.3g}", s.plant.states[static_cast<std::size_t>(i)].name,
                 std::sqrt(k.covariance()(i, i)));
    fmt::print(print, "\nestimation-error eigenvalues eig(exp((A - L C) dt)) (z):\n");
    for (const auto& z : eig) fmt::print(print, "  {}\n", Complex(z));
  }
  return j;
}

json EstimatorReport(const scenario::Scenario& s, const estimation::StateEstimator& e, std::FILE* print) {
  if (const auto* kb = dynamic_cast<const estimation::KalmanBucyObserver*>(&e)) return KalmanBucyReport(s, *kb, print);
  const auto* kf = dynamic_cast<const estimation::KalmanFilter*>(&e);
  if (!kf) throw InvalidArgument("the estimator is of an unknown kind");
  const estimation::KalmanFilter& k = *kf;
  const Index n = k.num_states(), na = k.num_filter_states();
  const Matrix& M = k.steady_gain();
  const Matrix Ae = (Matrix::Identity(na, na) - M * k.C()) * k.Phi();
  const auto eig = control::lq::Eigenvalues(Ae);
  json j;
  j["type"] = "kalman";
  j["mode"] = s.estimator.mode;
  j["measured"] = s.estimator.measured;
  j["output_disturbance"] = s.estimator.output_disturbance;
  j["gain"] = Rows(M);
  j["dare_residual"] = k.dare_residual();
  j["prior_covariance"] = Rows(k.steady_prior_covariance());
  j["posterior_covariance"] = Rows(k.steady_posterior_covariance());
  json sd = json::object();
  for (Index i = 0; i < n; ++i)
    sd[s.plant.states[static_cast<std::size_t>(i)].name] = std::sqrt(k.steady_posterior_covariance()(i, i));
  j["posterior_std"] = sd;
  j["error_eigenvalues"] = SampledEigs(eig, s.simulation.sample_time);
  if (print) {
    fmt::print(print, "estimator: {} Kalman filter on [{}]{}; DARE residual {:.3g}\n", s.estimator.mode,
               fmt::join(s.estimator.measured, ", "), s.estimator.output_disturbance ? " with output disturbances" : "",
               k.dare_residual());
    PrintMatrix(print, "steady-state filter gain M (x(k|k) = x(k|k-1) + M innovation):", M);
    fmt::print(print, "steady-state posterior standard deviations:");
    for (Index i = 0; i < n; ++i)
      fmt::print(print, " {} {:.3g}", s.plant.states[static_cast<std::size_t>(i)].name,
                 std::sqrt(k.steady_posterior_covariance()(i, i)));
    fmt::print(print, "\nestimation-error eigenvalues eig((I - M C) Phi) (z):\n");
    for (const auto& z : eig) fmt::print(print, "  {}\n", Complex(z));
  }
  return j;
}

json DmcReport(const scenario::Scenario& s, const control::DmcController& c, std::FILE* print) {
  const auto& d = c.design();
  json j;
  j["type"] = "dmc";
  j["model_horizon"] = d.N;
  j["prediction_horizon"] = d.P;
  j["move_times"] = d.move_times;
  j["qp_variables"] = d.nv;
  j["constrained"] = d.has_constraints;
  j["hessian_condition"] = d.hessian_condition;
  j["hessian_regularised"] = d.hessian_regularised;
  j["gain"] = Rows(d.K_unconstrained);
  j["reference_gain"] = Rows(d.K_reference_now);
  j["estimator_gain"] = Rows(d.estimator_gain.transpose());
  // The disturbance-lag tail beyond the model horizon (per output: z += g e, z ← α z at each shift).
  j["estimator_tail_gain"] = std::vector<double>(d.tail_gain.data(), d.tail_gain.data() + d.tail_gain.size());
  j["estimator_tail_decay"] = std::vector<double>(d.tail_decay.data(), d.tail_decay.data() + d.tail_decay.size());
  j["step_response_last"] = Rows(d.S.bottomRows(d.ny));
  // The QP's constraint rows, and per output the prediction step from which the settled horizon
  // is folded into one or two rows (null: not folded).
  j["qp_rows"] = c.num_qp_rows();
  json settled = json::array();
  for (int o = 0; o < d.ny; ++o) {
    const bool folded = d.folded() && d.settled[static_cast<std::size_t>(o)].from <= d.P;
    settled.push_back(folded ? json(d.settled[static_cast<std::size_t>(o)].from) : json(nullptr));
  }
  j["settled_from"] = settled;
  json out;
  out["controller"] = j;
  out["warnings"] = json::array();
  if (print) {
    fmt::print(print, "{}: step-response (DMC) MPC, legacy cmpc semantics\n", s.name);
    fmt::print(print, "  N = {}, P = {}, moves at samples [{}], {} QP variable(s), {}\n", d.N, d.P,
               fmt::join(d.move_times, ", "), d.nv, d.has_constraints ? "constrained" : "unconstrained");
    fmt::print(print, "  move Hessian condition number {:.4g}{}\n", d.hessian_condition,
               d.hessian_regularised ? " (regularised)" : "");
    if (d.has_constraints) fmt::print(print, "  {} QP constraint row(s)\n", c.num_qp_rows());
    for (int o = 0; o < d.ny && d.folded(); ++o) {
      const auto& f = d.settled[static_cast<std::size_t>(o)];
      if (f.from > d.P) continue;
      fmt::print(print,
                 "  output {}: prediction steps {}..{} settled (folded into {} limit row(s), {} cost column(s))\n",
                 s.plant.outputs[static_cast<std::size_t>(o)].name, f.from, d.P, f.keep_last ? 2 : 1, f.affine ? 2 : 1);
    }
    PrintMatrix(print, "  S_N (steady-state gain of the model):", d.S.bottomRows(d.ny));
    PrintMatrix(print, "  first-move gain on a constant reference (K_r):", d.K_reference_now);
    fmt::print(print, "  estimator gains K_1..K_3 per output: ");
    for (int o = 0; o < d.ny; ++o)
      fmt::print(print, "[{:.4g} {:.4g} {:.4g}] ", d.estimator_gain(0, o), d.estimator_gain(std::min(1, d.N - 1), o),
                 d.estimator_gain(std::min(2, d.N - 1), o));
    if (d.has_tail) {
      fmt::print(print, "\n  disturbance-lag tail beyond N (gain, decay) per output: ");
      for (int o = 0; o < d.ny; ++o) fmt::print(print, "({:.4g}, {:.4g}) ", d.tail_gain(o), d.tail_decay(o));
    }
    fmt::print(print, "\n  (closed-loop poles and margins: uavmpc analyze)\n");
  }
  return out;
}

template <typename... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <typename... F>
Overloaded(F...) -> Overloaded<F...>;

/// The controller BuildController made for the scenario's type (throws if the row broke that contract).
template <typename C>
const C& As(const control::Controller& c) {
  const auto* p = dynamic_cast<const C*>(&c);
  if (!p) throw InvalidArgument("the built controller does not match the scenario's controller type");
  return *p;
}
}  // namespace

std::string DesignReport(const scenario::Scenario& s, const scenario::RunSetup& setup, std::FILE* print) {
  const control::Controller& c = *setup.controller;
  // One report per controller type (the registry's alternatives, scenario/controller_spec.hpp);
  // a type without one does not compile.
  json report = std::visit(
      Overloaded{
          [&](const scenario::DmcSpec&) { return DmcReport(s, As<control::DmcController>(c), print); },
          [&](const scenario::LaguerreSpec&) { return LaguerreReport(s, As<control::LaguerreController>(c), print); },
          [&](const scenario::MpcSpec&) { return MpcReport(s, As<control::DiscreteMpcController>(c), print); },
          [&](const scenario::LqrSpec&) { return LqReport(s, As<control::LqController>(c), print); },
          [&](const scenario::RhlqSpec&) { return LqReport(s, As<control::LqController>(c), print); },
          [&](const scenario::PidSpec& p) { return PidReport(s, p, As<control::PidController>(c), print); },
          [&](const scenario::PathMpcSpec& p) {
            return PathMpcReport(s, p, As<mission::PathMpcLoopController>(c), print);
          },
      },
      s.controller);
  if (setup.settings.estimator) report["estimator"] = EstimatorReport(s, *setup.settings.estimator, print);
  for (const auto& w : setup.warnings) report["warnings"].push_back(w);
  report["scenario"] = s.name;
  if (print)
    for (const auto& w : setup.warnings) fmt::print(print, "warning: {}\n", w);
  return report.dump(2);
}

}  // namespace uavmpc::io
