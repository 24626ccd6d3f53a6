// DMC (legacy cmpc semantics): gains against an independent construction, closed-loop invariants
// on an exactly discretised plant (no CVODE here), constraints, soft limits, feed-forward.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "control/conditioning.hpp"
#include "control/dmc/dmc_controller.hpp"
#include "core/error.hpp"
#include "models/discretize.hpp"
#include "models/transfer_function.hpp"
#include "models/transfer_matrix.hpp"
#include "target_enumeration.hpp"

using namespace uavmpc;
using namespace uavmpc::control;
using Approx = Catch::Detail::Approx;

namespace {
const double K = 1.1965, T = 0.0502, dt = 0.1;
const double kInf = std::numeric_limits<double>::infinity();

DmcSettings PaperSettings() {
  DmcSettings s;
  s.sample_period = dt;
  s.model_horizon = 60;
  s.prediction_horizon = 50;
  s.move_blocks = BlocksFromControlHorizon(5, 50);
  s.output_weight = Matrix::Ones(1, 1);
  s.move_weight = Matrix::Ones(1, 1);
  s.u_min = Matrix::Constant(1, 1, -kInf);
  s.u_max = Matrix::Constant(1, 1, kInf);
  s.du_max = Matrix::Constant(1, 1, kInf);
  s.y_min = Matrix::Constant(1, 1, -kInf);
  s.y_max = Matrix::Constant(1, 1, kInf);
  return s;
}
DmcModel PaperModel() { return {models::ToStateSpace({{K}, {T, 1.0}, 0.0}), {}, {}, {}}; }

/// Settings for nu inputs and ny outputs without limits: horizons N, P, M, unit output weights and
/// one move weight.
DmcSettings Unlimited(int nu, int ny, int N, int P, int M, double move_weight) {
  DmcSettings s;
  s.sample_period = dt;
  s.model_horizon = N;
  s.prediction_horizon = P;
  s.move_blocks = BlocksFromControlHorizon(M, P);
  s.output_weight = Matrix::Ones(1, ny);
  s.move_weight = Matrix::Constant(1, nu, move_weight);
  s.u_min = Matrix::Constant(1, nu, -kInf);
  s.u_max = Matrix::Constant(1, nu, kInf);
  s.du_max = Matrix::Constant(1, nu, kInf);
  s.y_min = Matrix::Constant(1, ny, -kInf);
  s.y_max = Matrix::Constant(1, ny, kInf);
  return s;
}

/// The dynamic matrix of the paper's lag built independently: S_k = K (1 − e^{−k Δt/T}), moves at
/// samples 0 … M−1 (P × M).
Matrix PaperDynamicMatrix(int P, int M) {
  Matrix Su = Matrix::Zero(P, M);
  for (int j = 1; j <= P; ++j)
    for (int b = 0; b < M; ++b)
      if (j > b) Su(j - 1, b) = K * (1 - std::exp(-(j - b) * dt / T));
  return Su;
}

/// The exact ZOH plant y_{k+1} = a y_k + b u_k (+ an output disturbance), independent of CVODE.
struct ExactLag {
  double a = std::exp(-dt / T), b = K * (1 - std::exp(-dt / T)), y = 0;
  void Step(double u) { y = a * y + b * u; }
};

struct Run {
  std::vector<double> y, u;
  std::vector<StepInfo> info;
};
Run CloseLoop(DmcController& c, int steps, double r, double output_disturbance_from = -1, double dist = 0) {
  ExactLag plant;
  Run run;
  Matrix R = Matrix::Constant(1, c.preview_length() + 1, r);
  Vector none(0);
  for (int k = 0; k < steps; ++k) {
    const double d = (output_disturbance_from >= 0 && k >= output_disturbance_from) ? dist : 0.0;
    Vector y(1);
    y << plant.y + d;
    const double u = c.Step(y, R, none)(0);
    run.y.push_back(y(0));
    run.u.push_back(u);
    run.info.push_back(c.last_step());
    plant.Step(u);
  }
  return run;
}
}  // namespace

TEST_CASE("Blocks from a scalar control horizon", "[dmc]") {
  CHECK(BlocksFromControlHorizon(5, 50) == std::vector<int>{1, 1, 1, 1, 46});
  CHECK(BlocksFromControlHorizon(1, 1) == std::vector<int>{1});
  CHECK_THROWS_AS(BlocksFromControlHorizon(6, 5), InvalidArgument);
  CHECK_THROWS_AS(BlocksFromControlHorizon(0, 5), InvalidArgument);
}

TEST_CASE("DMC estimator gains", "[dmc]") {
  // No filter, step disturbance: the whole mismatch, K_j = 1.
  CHECK(DmcEstimatorGains(dt, 0, 0, 60).isApproxToConstant(1.0));
  // A noise filter alone: K_j = f_a = 1 - exp(-dt/tau_f) for every j.
  CHECK(DmcEstimatorGains(dt, 0.2, 0, 10).isApproxToConstant(1 - std::exp(-0.5)));
  // With a disturbance lag: K_1 = f_a, then increasing to f_a + f_b/(1 - alpha).
  const double fa = 1 - std::exp(-0.5), alpha = std::exp(-0.2);
  const double fb = alpha * fa * fa / (1 + alpha - alpha * fa);
  const Vector Kd = DmcEstimatorGains(dt, 0.2, 0.5, 400);
  CHECK(Kd(0) == Approx(fa));
  CHECK(Kd(1) == Approx(fa + fb));
  CHECK(Kd(2) == Approx(fa + fb * (1 + alpha)));
  for (int j = 1; j < 400; ++j) CHECK(Kd(j) >= Kd(j - 1));
  CHECK(Kd(399) == Approx(fa + fb / (1 - alpha)).epsilon(1e-9));
}

TEST_CASE("Unconstrained DMC gain equals (SuᵀΓ²Su + Λ²)⁻¹SuᵀΓ² built from the closed-form step response", "[dmc]") {
  const double ywt = 1.5, uwt = 0.7;
  auto s = PaperSettings();
  s.output_weight(0, 0) = ywt;
  s.move_weight(0, 0) = uwt;
  DmcController c(PaperModel(), s);
  // Independent construction: S_k = K (1 - e^{-k dt/T}), moves at samples 0..4.
  const int P = 50, M = 5;
  const Matrix Su = PaperDynamicMatrix(P, M);
  const Matrix H = ywt * ywt * Su.transpose() * Su + uwt * uwt * Matrix::Identity(M, M);
  const Matrix gain = H.ldlt().solve(ywt * ywt * Su.transpose());
  REQUIRE(c.design().K_unconstrained.cols() == P);
  CHECK((c.design().K_unconstrained.row(0) - gain.row(0)).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((c.design().Su - Su).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_FALSE(c.design().has_constraints);
  // The first move from rest is the gain times the error: Σ_j K_j · 5.
  Vector y = Vector::Zero(1), none(0);
  Matrix R = Matrix::Constant(1, P + 1, 5.0);
  CHECK(c.Step(y, R, none)(0) == Approx(gain.row(0).sum() * 5.0).epsilon(1e-12));
}

TEST_CASE("Paper Fig. 4 loop on the exact plant: no mismatch, monotone, u → r/K", "[dmc]") {
  DmcController c(PaperModel(), PaperSettings());
  const Run run = CloseLoop(c, 61, 5.0);
  for (std::size_t k = 0; k < run.y.size(); ++k) CHECK(run.info[k].status == StepStatus::kUnconstrained);
  for (std::size_t k = 1; k < run.y.size(); ++k) {
    CHECK(run.y[k] >= run.y[k - 1] - 1e-12);  // monotone
    CHECK(run.y[k] <= 5.0 + 1e-9);            // no overshoot
  }
  CHECK(run.y.back() == Approx(5.0).epsilon(1e-9));
  CHECK(run.u.back() == Approx(5.0 / K).epsilon(1e-9));
  // Within 2 % of 5 deg/s after a few samples (docs/algorithms.md, DMC).
  CHECK(std::abs(run.y[4] - 5.0) < 0.1);
  // Plant = model and no disturbance: the prediction of y(k) is exact at every sample.
  DmcController c2(PaperModel(), PaperSettings());
  ExactLag plant;
  Matrix R = Matrix::Constant(1, 51, 5.0);
  Vector none(0);
  for (int k = 0; k < 30; ++k) {
    const double predicted = c2.prediction()(0);  // ŷ(k|k−1)
    CHECK(predicted == Approx(plant.y).margin(1e-12));
    Vector y(1);
    y << plant.y;
    plant.Step(c2.Step(y, R, none)(0));
  }
}

TEST_CASE("DMC rejects an output step disturbance without offset", "[dmc]") {
  DmcController c(PaperModel(), PaperSettings());
  const Run run = CloseLoop(c, 80, 5.0, 30, 1.0);
  CHECK(run.y.back() == Approx(5.0).epsilon(1e-8));
  CHECK(run.u.back() == Approx(4.0 / K).epsilon(1e-8));
}

TEST_CASE("Input and move limits hold at every sample and the QP is solved", "[dmc]") {
  auto s = PaperSettings();
  s.u_min(0, 0) = -4.5;
  s.u_max(0, 0) = 4.5;
  s.du_max(0, 0) = 1.0;
  DmcController c(PaperModel(), s);
  REQUIRE(c.design().has_constraints);
  const Run run = CloseLoop(c, 61, 5.0);
  double prev = 0;
  bool move_limit_active = false;
  for (std::size_t k = 0; k < run.u.size(); ++k) {
    CHECK(run.info[k].status == StepStatus::kSolved);
    CHECK(std::abs(run.u[k]) <= 4.5 + 1e-9);
    CHECK(std::abs(run.u[k] - prev) <= 1.0 + 1e-9);
    move_limit_active = move_limit_active || std::abs(std::abs(run.u[k] - prev) - 1.0) < 1e-9;
    prev = run.u[k];
  }
  CHECK(move_limit_active);
  CHECK(run.u.back() == Approx(5.0 / K).epsilon(1e-8));
}

TEST_CASE("A hard output limit below the set-point holds on the exact plant", "[dmc]") {
  auto s = PaperSettings();
  s.y_max(0, 0) = 4.8;
  DmcController c(PaperModel(), s);
  const Run run = CloseLoop(c, 61, 5.0);
  for (std::size_t k = 0; k < run.y.size(); ++k) {
    CHECK(run.info[k].status == StepStatus::kSolved);
    CHECK(run.y[k] <= 4.8 + 1e-9);
  }
  CHECK(run.y.back() == Approx(4.8).epsilon(1e-8));
}

TEST_CASE("Conflicting hard output limits: infeasible with fallback, soft limits solve with slack", "[dmc]") {
  auto s = PaperSettings();
  s.y_min(0, 0) = 4.9;  // with 0 ≤ y(k+1) reachable from rest only up to K·|Δu| limits
  s.du_max(0, 0) = 0.1;
  DmcController hard(PaperModel(), s);
  const Run rh = CloseLoop(hard, 3, 5.0);
  CHECK(rh.info[0].status == StepStatus::kInfeasible);
  CHECK(rh.info[0].fallback);
  CHECK(rh.u[0] == 0.0);  // hold
  s.soft_output_limits = true;
  DmcController soft(PaperModel(), s);
  const Run rs = CloseLoop(soft, 3, 5.0);
  CHECK(rs.info[0].status == StepStatus::kSolved);
  CHECK(rs.info[0].slack > 1.0);
  CHECK(std::abs(rs.u[0]) <= 0.1 + 1e-9);
}

TEST_CASE("A measured disturbance is fed forward: the prediction stays exact", "[dmc]") {
  // y = plant + 0.5·d (a static disturbance path), d steps at sample 10 and is measured.
  DmcModel model = PaperModel();
  model.measured.push_back(
      models::ContinuousLti(Matrix(0, 0), Matrix(0, 1), Matrix(1, 0), Matrix::Constant(1, 1, 0.5)));
  DmcController c(model, PaperSettings());
  ExactLag plant;
  Matrix R = Matrix::Constant(1, 51, 5.0);
  for (int k = 0; k < 40; ++k) {
    Vector d(1);
    d << (k >= 10 ? 2.0 : 0.0);
    Vector y(1);
    y << plant.y + 0.5 * d(0);
    const double u = c.Step(y, R, d)(0);
    // After the feed-forward update the correction is zero: Y(k|k)[0] was predicted exactly.
    plant.Step(u);
    if (k == 39) CHECK(y(0) == Approx(5.0).epsilon(1e-9));
  }
}

TEST_CASE("An integrating output (1/s) is tracked with linear extrapolation beyond N", "[dmc]") {
  auto s = PaperSettings();
  s.model_horizon = 20;
  s.prediction_horizon = 30;
  s.move_blocks = BlocksFromControlHorizon(3, 30);
  s.integrating_outputs = {true};
  DmcModel model{models::ToStateSpace({{1.0}, {1.0, 0.0}, 0.0}), {}, {}, {}};
  DmcController c(model, s);
  double y = 0;
  Matrix R = Matrix::Constant(1, 31, 2.0);
  Vector none(0);
  for (int k = 0; k < 200; ++k) {
    Vector yv(1);
    yv << y;
    const double u = c.Step(yv, R, none)(0);
    y += dt * u;  // exact ZOH of 1/s
  }
  CHECK(y == Approx(2.0).epsilon(1e-6));
}

TEST_CASE("Invalid DMC settings are rejected", "[dmc]") {
  auto s = PaperSettings();
  s.prediction_horizon = 0;
  CHECK_THROWS_AS(DmcController(PaperModel(), s), InvalidArgument);
  s = PaperSettings();
  s.move_weight(0, 0) = -1;
  CHECK_THROWS_AS(DmcController(PaperModel(), s), InvalidArgument);
  s = PaperSettings();
  s.u_min(0, 0) = 5;
  s.u_max(0, 0) = 4;
  CHECK_THROWS_AS(DmcController(PaperModel(), s), InvalidArgument);
}

TEST_CASE("Horizon limit lists of different lengths are compared row by row", "[dmc]") {
  // min: [-4, -3] with max: 4 (a form the scenario accepts: the last entry repeats). The lists were
  // compared element by element out of bounds (Eigen's size assertion in a checked build).
  auto s = PaperSettings();
  s.u_min = Matrix(2, 1);
  s.u_min << -4.0, -3.0;
  s.u_max = Matrix::Constant(1, 1, 4.0);
  DmcController c(PaperModel(), s);
  REQUIRE(c.design().has_constraints);
  const Run run = CloseLoop(c, 61, 5.0);
  for (std::size_t k = 0; k < run.u.size(); ++k) {
    CHECK(run.info[k].status == StepStatus::kSolved);
    CHECK(run.u[k] <= 4.0 + 1e-9);
    CHECK(run.u[k] >= -3.0 - 1e-9);  // the applied move is the first: row 0 allows -4, the rows after -3
  }
  CHECK(run.u.back() == Approx(4.0).epsilon(1e-8));  // 5 / K = 4.18 is above the limit
  // A second row that crosses the other list's single row is caught, whichever list is longer.
  auto crossing = PaperSettings();
  crossing.u_min = Matrix::Constant(1, 1, -3.0);
  crossing.u_max = Matrix(2, 1);
  crossing.u_max << 4.0, -3.5;
  CHECK_THROWS_AS(DmcController(PaperModel(), crossing), InvalidArgument);
}

namespace dmc_tail_test {
/// K_j of the estimator by its closed form, for any j ≥ 1 (beyond the model horizon too).
double GainClosedForm(int j, double tau_f, double tau_d) {
  const double fa = tau_f > 0 ? 1 - std::exp(-dt / tau_f) : 1.0, alpha = std::exp(-dt / tau_d);
  const double fb = alpha * fa * fa / (1 + alpha - alpha * fa);
  return fa + fb * (1 - std::pow(alpha, j - 1)) / (1 - alpha);
}
/// S_j of the paper's lag, held beyond N (stable) or extrapolated linearly (integrating).
double StepCoefficient(int j, int N, bool integrating) {
  auto s = [](int i) { return K * (1 - std::exp(-i * dt / T)); };
  if (j <= N) return s(j);
  return integrating ? s(N) + (j - N) * (s(N) - s(N - 1)) : s(N);
}
}  // namespace dmc_tail_test

TEST_CASE("DMC with a disturbance lag predicts as the superposition of its corrections beyond N", "[dmc]") {
  // The legacy estimator's predictions written out: ŷ(k+i|k) = Σ_m S_{k−m+i} Δu_m + Σ_m K_{k−m+i+1} e_m
  // with K_j continued past the model horizon by its closed form, e_m = y_m − ŷ(m|m−1). Without the
  // tail state the held last element keeps K_N e and the prediction drifts (a few 1e-6 here).
  using namespace dmc_tail_test;
  const double tau_f = 0.2, tau_d = 0.5;
  struct Case {
    int P;
    bool integrating;
    bool constrained;
  };
  for (const Case c : {Case{50, false, false}, Case{80, false, false}, Case{80, false, true}, Case{50, true, false},
                       Case{80, true, true}}) {
    INFO("P " << c.P << (c.integrating ? " integrating" : " stable") << (c.constrained ? " constrained" : ""));
    auto s = PaperSettings();
    const int N = s.model_horizon, P = c.P;
    s.prediction_horizon = P;
    s.move_blocks = BlocksFromControlHorizon(5, P);
    s.noise_filter_time_constant = Vector::Constant(1, tau_f);
    s.disturbance_time_constant = Vector::Constant(1, tau_d);
    s.integrating_outputs = {c.integrating};
    if (c.constrained) s.u_max = Matrix::Constant(1, 1, 1e6);  // a QP whose limit never binds
    DmcController dmc(PaperModel(), s);
    REQUIRE(dmc.design().has_constraints == c.constrained);
    REQUIRE(dmc.design().has_tail);
    const Matrix R = Matrix::Constant(1, P + 1, 2.0);
    std::vector<double> du, e;
    double worst_prediction = 0, worst_move = 0, scale = 0;
    double u_prev = 0;
    for (int k = 0; k < 400; ++k) {
      // The measurement: a lag response plus a drifting disturbance and a wobble.
      const double y = 1.5 * (1 - std::exp(-0.05 * k)) + 0.002 * k + 0.3 * std::sin(0.7 * k);
      // ŷ(k+i|·) with the moves before k and the corrections up to `last`.
      auto predict = [&](int i, int last) {
        double v = 0;
        for (int m = 0; m < k; ++m) v += StepCoefficient(k - m + i, N, c.integrating) * du[static_cast<std::size_t>(m)];
        for (int m = 0; m <= last; ++m)
          v += GainClosedForm(k - m + i + 1, tau_f, tau_d) * e[static_cast<std::size_t>(m)];
        return v;
      };
      e.push_back(y - predict(0, k - 1));
      // The unconstrained move on the free response over the horizon, the correction at k included.
      Vector E(P);
      for (int j = 1; j <= P; ++j) E(j - 1) = R(0, j) - predict(j, k);
      const double du_indep = dmc.design().K_unconstrained.row(0).dot(E);
      const double u = dmc.Step(Vector::Constant(1, y), R, Vector())(0);
      // model_prediction(): ŷ(k|k−1), the prediction before this step's correction.
      REQUIRE(dmc.model_prediction() != nullptr);
      worst_prediction = std::max(worst_prediction, std::abs((*dmc.model_prediction())(0) - predict(0, k - 1)));
      du.push_back(u - u_prev);
      u_prev = u;
      worst_move = std::max(worst_move, std::abs(du.back() - du_indep));
      // The controller's prediction state after the step: ŷ(k+1+i|k), i = 0 … N−1.
      const Vector& Y = dmc.prediction();
      for (int i = 0; i < N; ++i) {
        double v = 0;
        for (int m = 0; m <= k; ++m)
          v += StepCoefficient(k + 1 - m + i, N, c.integrating) * du[static_cast<std::size_t>(m)];
        for (int m = 0; m <= k; ++m)
          v += GainClosedForm(k + 1 - m + i + 1, tau_f, tau_d) * e[static_cast<std::size_t>(m)];
        worst_prediction = std::max(worst_prediction, std::abs(Y(i) - v));
        scale = std::max(scale, std::abs(v));
      }
    }
    INFO("worst prediction error " << worst_prediction << " of " << scale << ", worst move error " << worst_move);
    CHECK(worst_prediction <= 1e-11 * scale);
    CHECK(worst_move <= 1e-11 * scale);
  }
}

TEST_CASE("DMC accepts a zero move weight where the move Hessian stays positive definite", "[dmc]") {
  // uwt = 0: the gain is the least-squares one, (S_uᵀS_u)⁻¹S_uᵀ, from the closed-form step response.
  auto s = PaperSettings();
  s.move_weight = Matrix::Zero(1, 1);
  DmcController c(PaperModel(), s);
  const int P = 50, M = 5;
  const Matrix Su = PaperDynamicMatrix(P, M);
  const Matrix gain = (Su.transpose() * Su).ldlt().solve(Su.transpose());
  CHECK(c.design().hessian_condition < kMaxZeroWeightCondition);
  CHECK((c.design().K_unconstrained.row(0) - gain.row(0)).cwiseAbs().maxCoeff() < 1e-8 * gain.row(0).norm());
  // Only the last prediction step weighted, two free moves: S_uᵀΓ²S_u has rank 1.
  auto singular = PaperSettings();
  singular.prediction_horizon = 2;
  singular.move_blocks = BlocksFromControlHorizon(2, 2);
  singular.output_weight = Matrix(2, 1);
  singular.output_weight << 0.0, 1.0;
  singular.move_weight = Matrix::Zero(1, 1);
  CHECK_THROWS_WITH(DmcController(PaperModel(), singular), Catch::Contains("condition number"));
  singular.move_weight = Matrix::Constant(1, 1, 0.1);  // a positive weight keeps it strictly convex
  CHECK_NOTHROW(DmcController(PaperModel(), singular));
}

namespace dmc_fold_test {
/// A closed loop of a DMC controller on an exactly discretised plant (ZOH, independent of the
/// controller's model, which may differ from it), with an output step disturbance from sample 30.
struct FoldRun {
  std::vector<Vector> u;
  int constrained_steps = 0;  // samples with an active constraint
  int solved_steps = 0;
  Index rows = 0;  // the QP's constraint rows
  DmcDesign design;
};
FoldRun RunFoldLoop(const DmcModel& model, DmcSettings s, bool fold, const models::ContinuousLti& plant,
                    const Vector& r, const Vector& disturbance) {
  s.fold_settled_horizon = fold;
  DmcController c(model, s);
  const auto p = models::DiscretizeZoh(plant, s.sample_period);
  Vector x = Vector::Zero(p.Phi.rows());
  const Matrix R = r.replicate(1, c.preview_length() + 1);
  FoldRun run;
  run.rows = c.num_qp_rows();
  run.design = c.design();
  for (int k = 0; k < 160; ++k) {
    Vector y = p.C * x;
    if (k >= 30) y += disturbance;
    const Vector u = c.Step(y, R, Vector());
    run.u.push_back(u);
    if (c.last_step().active > 0) ++run.constrained_steps;
    if (c.last_step().status == StepStatus::kSolved) ++run.solved_steps;
    x = p.Phi * x + p.Gamma * u;
  }
  return run;
}

/// Two first-order lags with a cross coupling (2 inputs, 2 outputs), gains k, time constants tau.
models::ContinuousLti TwoByTwo(double k, double tau) {
  Matrix A(2, 2), B(2, 2), C = Matrix::Identity(2, 2), D = Matrix::Zero(2, 2);
  A << -1 / tau, 0, 0, -1 / (2 * tau);
  B << k / tau, 0.3 * k / tau, -0.2 * k / (2 * tau), k / (2 * tau);
  return {A, B, C, D};
}
}  // namespace dmc_fold_test

TEST_CASE("DMC folds the settled horizon into one or two rows without changing the moves", "[dmc]") {
  // Beyond J = N + the last move time every move has reached the end of the step response: the
  // rows there are equal (stable), affine (integrating) or monotone (disturbance lag) in j, so the
  // folded QP must give the moves of the textbook one with every step its own row, on closed loops
  // where the output limit binds. Independent of the fold: the unfolded controller.
  using namespace dmc_fold_test;
  struct Case {
    const char* name;
    DmcModel model;
    models::ContinuousLti plant;
    DmcSettings settings;
    Vector r, disturbance;
    Index full_rows, folded_rows;  // expected QP rows without and with the fold
    bool folds;
    bool binds = true;  // a limit binds at 20 samples or more (else none ever does)
  };
  std::vector<Case> cases;
  const auto lag = [](double k) { return models::ToStateSpace({{k}, {T, 1.0}, 0.0}); };
  {  // the paper's lag, an output limit below the set-point: rows J … P equal, one kept
    auto s = PaperSettings();
    s.prediction_horizon = 200;
    s.move_blocks = BlocksFromControlHorizon(10, 200);
    s.y_max = Matrix::Constant(1, 1, 4.8);
    cases.push_back(
        {"stable", PaperModel(), lag(K), s, Vector::Constant(1, 5.0), Vector::Constant(1, 0.3), 200, 69, true});
    // A disturbance lag and a plant gain 10 % off: the tail z ≠ 0, rows J and P kept.
    s.noise_filter_time_constant = Vector::Constant(1, 0.2);
    s.disturbance_time_constant = Vector::Constant(1, 3.0);  // α^(N−1) = 0.14: a tail that matters
    // The limit from step 31 on only, so that the early rows do not fix the first move alone.
    s.y_max = (Matrix(31, 1) << Matrix::Constant(30, 1, kInf), 4.8).finished();
    cases.push_back({"stable, disturbance lag", PaperModel(), lag(1.1 * K), s, Vector::Constant(1, 5.0),
                     Vector::Constant(1, 0.3), 170, 40, true});
    // Horizon-varying limits, then weights: J moves past their last listed row.
    s.y_max = (Matrix(80, 1) << Matrix::Constant(30, 1, kInf), Matrix::Constant(49, 1, 4.9), 4.8).finished();
    cases.push_back({"listed limits", PaperModel(), lag(1.1 * K), s, Vector::Constant(1, 5.0), Vector::Constant(1, 0.3),
                     170, 51, true});  // J = 80: rows 31 … 80 and P
    s.y_max = Matrix::Constant(1, 1, kInf);
    s.u_max = Matrix::Constant(1, 1, 1e6);  // a QP whose limit never binds: the cost decides
    s.output_weight = (Matrix(85, 1) << Matrix::Constant(84, 1, 2.0), 1.0).finished();
    cases.push_back({"listed weights", PaperModel(), lag(1.1 * K), s, Vector::Constant(1, 5.0),
                     Vector::Constant(1, 0.3), 10, 10, true, false});  // the 10 input rows only
  }
  {  // an integrating output (1/s): rows affine in j, J and P kept, two cost columns
    auto s = PaperSettings();
    s.model_horizon = 20;
    s.prediction_horizon = 120;
    s.move_blocks = BlocksFromControlHorizon(3, 120);
    s.integrating_outputs = {true};
    s.y_max = Matrix::Constant(1, 1, 1.9);
    const DmcModel model{models::ToStateSpace({{1.0}, {1.0, 0.0}, 0.0}), {}, {}, {}};
    cases.push_back({"integrating", model, models::ToStateSpace({{1.2}, {1.0, 0.0}, 0.0}), s, Vector::Constant(1, 2.0),
                     Vector::Constant(1, 0.1), 120, 22 + 1, true});  // J = N + 2
    // With the disturbance lag an integrating output's prediction is neither affine nor monotone.
    s.noise_filter_time_constant = Vector::Constant(1, 0.2);
    s.disturbance_time_constant = Vector::Constant(1, 0.5);
    cases.push_back({"integrating, disturbance lag", model, models::ToStateSpace({{1.2}, {1.0, 0.0}, 0.0}), s,
                     Vector::Constant(1, 2.0), Vector::Constant(1, 0.1), 120, 120, false});
  }
  {  // two inputs, two outputs, soft limits on both (two rows per kept step and output)
    auto s = Unlimited(2, 2, 40, 150, 4, 0.5);
    s.y_min = Matrix::Constant(1, 2, -1.0);
    s.y_max = (Matrix(1, 2) << 0.8, 1.5).finished();
    s.soft_output_limits = true;
    const DmcModel model{TwoByTwo(1.0, 0.3), {}, {}, {}};
    cases.push_back({"2x2 soft", model, TwoByTwo(1.15, 0.35), s, (Vector(2) << 1.0, -0.5).finished(),
                     (Vector(2) << 0.05, 0.1).finished(), 2 * 2 * 150, 2 * 2 * 43, true});
  }
  for (const auto& c : cases) {
    INFO(c.name);
    const FoldRun folded = RunFoldLoop(c.model, c.settings, true, c.plant, c.r, c.disturbance);
    const FoldRun full = RunFoldLoop(c.model, c.settings, false, c.plant, c.r, c.disturbance);
    CHECK(folded.design.folded() == c.folds);
    CHECK_FALSE(full.design.folded());
    CHECK(full.rows == c.full_rows);
    CHECK(folded.rows == c.folded_rows);
    // The output limit binds (the test means something), every QP solved in both.
    CHECK((c.binds ? full.constrained_steps >= 20 : full.constrained_steps == 0));
    CHECK(folded.constrained_steps == full.constrained_steps);
    CHECK(folded.solved_steps == 160);
    CHECK(full.solved_steps == 160);
    double worst = 0, scale = 0;
    for (std::size_t k = 0; k < full.u.size(); ++k) {
      worst = std::max(worst, (folded.u[k] - full.u[k]).cwiseAbs().maxCoeff());
      scale = std::max(scale, full.u[k].cwiseAbs().maxCoeff());
    }
    INFO("worst move difference " << worst << " of " << scale);
    CHECK(worst <= 1e-10 * scale);
  }
}

TEST_CASE("DMC steady-state target: the closest reachable steady state, as a closed form and by enumeration",
          "[dmc][target]") {
  using uavmpc::test::TargetByEnumeration;
  SECTION("SISO: r above an output limit and an input limit, the target is min(r, y_max, y_inf + K(u_max - u))") {
    auto s = PaperSettings();
    s.y_max = Matrix::Constant(1, 1, 4.8);
    s.u_max = Matrix::Constant(1, 1, 4.3);  // y = K·4.3 = 5.14 reachable, then the disturbance takes it
    s.target.enabled = true;
    DmcController c(PaperModel(), s);
    ExactLag plant;
    const Matrix R = Matrix::Constant(1, c.preview_length() + 1, 5.0);
    double u_prev = 0, worst = 0;
    int output_bound = 0, input_bound = 0;
    for (int k = 0; k < 120; ++k) {
      const double dist = k >= 40 ? -0.8 : 0.0;  // an output step: y_inf drops, the input limit binds
      const Vector y = Vector::Constant(1, plant.y + dist);
      const Vector& Yprev = c.prediction();
      const double yinf = Yprev(s.model_horizon - 1) + (y(0) - Yprev(0));  // K_j = 1: e added to all
      const double by_input = yinf + K * (4.3 - u_prev);
      const double expected = std::min({5.0, 4.8, by_input});
      const double u = c.Step(y, R, Vector())(0);
      REQUIRE(c.setpoint_target() != nullptr);
      worst = std::max(worst, std::abs((*c.setpoint_target())(0) - expected));
      output_bound += expected == 4.8;
      input_bound += expected == by_input;
      u_prev = u;
      plant.Step(u);
    }
    INFO("worst target error " << worst);
    CHECK(worst < 1e-7);
    CHECK(output_bound >= 20);
    CHECK(input_bound >= 20);
    CHECK(plant.y - 0.8 == Approx(K * 4.3 - 0.8).margin(1e-6));  // settled at the input limit's steady state
  }
  SECTION("SISO: a reachable set-point is the target itself and the moves do not change") {
    auto s = PaperSettings();
    s.y_max = Matrix::Constant(1, 1, 4.8);
    DmcController plain(PaperModel(), s);
    s.target.enabled = true;
    DmcController targeted(PaperModel(), s);
    const Matrix R = Matrix::Constant(1, s.prediction_horizon + 1, 3.0);
    ExactLag p1, p2;
    double worst_u = 0, worst_target = 0;
    for (int k = 0; k < 80; ++k) {
      const double u1 = plain.Step(Vector::Constant(1, p1.y), R, Vector())(0);
      const double u2 = targeted.Step(Vector::Constant(1, p2.y), R, Vector())(0);
      worst_u = std::max(worst_u, std::abs(u1 - u2));
      worst_target = std::max(worst_target, std::abs((*targeted.setpoint_target())(0) - 3.0));
      p1.Step(u1);
      p2.Step(u2);
    }
    CHECK(worst_u < 1e-12);
    CHECK(worst_target < 1e-12);
    CHECK(plain.setpoint_target() == nullptr);
  }
  SECTION("2 inputs, 3 outputs: more outputs than inputs, against the enumeration at every sample") {
    // Three first-order lags driven by two inputs: steady-state gain B (3 × 2), no exact solution.
    Matrix A = Matrix::Zero(3, 3), B(3, 2), C = Matrix::Identity(3, 3), D = Matrix::Zero(3, 2);
    A.diagonal() << -1 / 0.3, -1 / 0.4, -1 / 0.5;
    Matrix gain(3, 2);
    gain << 1.0, 0.4, -0.3, 1.2, 0.5, 0.8;
    for (int i = 0; i < 3; ++i) B.row(i) = -A(i, i) * gain.row(i);
    const models::ContinuousLti lti(A, B, C, D);
    auto s = Unlimited(2, 3, 60, 30, 3, 0.3);
    // The unconstrained compromise is u = (0.62, 0.55), y = (0.83, 0.47, 0.74): every limit below cuts it.
    s.u_max = (Matrix(1, 2) << 0.5, 1.0).finished();
    s.y_min = (Matrix(1, 3) << -kInf, -kInf, -0.2).finished();
    s.y_max = (Matrix(1, 3) << 0.7, kInf, 0.6).finished();
    s.target.enabled = true;
    s.target.output_weight = (Vector(3) << 1.0, 2.0, 0.5).finished();
    DmcController c({lti, {}, {}, {}}, s);
    const auto p = models::DiscretizeZoh(lti, s.sample_period);
    Vector x = Vector::Zero(3), u_prev = Vector::Zero(2);
    const Vector r = (Vector(3) << 1.0, 0.5, -0.3).finished();
    const Matrix SN = c.design().S.bottomRows(3);  // the model's steady-state gain (gain, to 1e-5)
    REQUIRE((SN - gain).cwiseAbs().maxCoeff() < 1e-4);
    const Matrix R = r.replicate(1, s.prediction_horizon + 1);
    const Vector u_lo = Vector::Constant(2, -kInf), u_hi = s.u_max.row(0).transpose();
    const Vector y_lo = s.y_min.row(0).transpose(), y_hi = s.y_max.row(0).transpose();
    double worst = 0;
    int limited = 0;
    for (int k = 0; k < 100; ++k) {
      Vector y = p.C * x;
      if (k >= 50) y += (Vector(3) << 0.2, -0.1, 0.3).finished();
      const Vector Yprev = c.prediction();
      const Vector yinf = Yprev.segment(59 * 3, 3) + (y - Yprev.head(3));
      const Vector expected = TargetByEnumeration(SN, s.target.output_weight, yinf, r, u_prev, u_lo, u_hi, y_lo, y_hi);
      const Vector u = c.Step(y, R, Vector());
      worst = std::max(worst, (*c.setpoint_target() - expected).cwiseAbs().maxCoeff());
      const Matrix W2 = s.target.output_weight.array().square().matrix().asDiagonal();
      const Vector unconstrained =
          yinf + SN * (SN.transpose() * W2 * SN).ldlt().solve(SN.transpose() * W2 * (r - yinf));
      limited += (unconstrained - expected).norm() > 1e-6;
      u_prev = u;
      x = p.Phi * x + p.Gamma * u;
    }
    INFO("worst target error " << worst << ", " << limited << " samples with a limit deciding");
    CHECK(worst < 1e-7);
    CHECK(limited >= 50);
  }
  SECTION("an integrating output has no steady state: refused") {
    auto s = PaperSettings();
    s.integrating_outputs = {true};
    s.target.enabled = true;
    CHECK_THROWS_AS(DmcController(PaperModel(), s), InvalidArgument);
  }
}

TEST_CASE("DMC on a fanned-out transfer matrix: each command's step response is its elements' own",
          "[dmc][transfer_matrix]") {
  // Wood–Berry (minutes): G_ij = K_ij e^{−θ_ij s}/(τ_ij s + 1), reflux's column with dead times 1 and 7.
  // S_k(i, j) = K_ij (1 − e^{−(kΔt − θ_ij)/τ_ij}) for kΔt > θ_ij, else 0: in closed form, with Δt = 0.4
  // so that the dead times fall between samples.
  const double Kw[2][2] = {{12.8, -18.9}, {6.6, -19.4}}, tau[2][2] = {{16.7, 21.0}, {10.9, 14.4}},
               theta[2][2] = {{1, 3}, {7, 3}};
  models::TransferMatrix G{2, 2, {}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) G.elements.push_back({{Kw[i][j]}, {tau[i][j], 1.0}, theta[i][j]});
  const auto r = models::MinimalRealization(G);
  REQUIRE(r.model.num_inputs() == 3);
  DmcSettings s;
  s.sample_period = 0.4;
  s.model_horizon = 200;
  s.prediction_horizon = 30;
  s.move_blocks = BlocksFromControlHorizon(3, 30);
  s.output_weight = Matrix::Ones(1, 2);
  s.move_weight = Matrix::Ones(1, 2);
  s.u_min = s.y_min = Matrix::Constant(1, 2, -kInf);
  s.u_max = s.du_max = s.y_max = Matrix::Constant(1, 2, kInf);
  const DmcController c(DmcModel{r.model, r.input_delays, {}, r.input_sources}, s);
  const auto& d = c.design();
  REQUIRE(d.nu == 2);
  REQUIRE(d.S.rows() == 201 * 2);
  double worst = 0;
  for (int k = 0; k <= 200; ++k)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const double t = k * 0.4 - theta[i][j];
        const double ref = t > 0 ? Kw[i][j] * (1 - std::exp(-t / tau[i][j])) : 0.0;
        worst = std::max(worst, std::abs(d.S(k * 2 + i, j) - ref));
      }
  CHECK(worst < 1e-11);
  CHECK(c.num_inputs() == 2);
}
