// The continuous Kalman–Bucy observer (estimation/kalman_bucy.hpp) and the per-sample process noise
// of the discrete filter (the dlqe convention): closed forms, Octave's lqe and dlqe, an independent
// fine integration of the observer ODE, and the linear model the loop analysis uses.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "allocation_counter.hpp"
#include "estimation/kalman_bucy.hpp"
#include "estimation/kalman_filter.hpp"
#include "models/discretize.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

namespace kalman_bucy_test {

namespace estimation = uavmpc::estimation;
namespace models = uavmpc::models;
using uavmpc::Matrix;
using uavmpc::Vector;

Matrix FromJson(const nlohmann::json& j) {
  Matrix m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) m(r, c) = j[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  return m;
}

nlohmann::json Oracle() {
  std::ifstream f(std::string(UAVMPC_SOURCE_DIR) + "/data/octave/estimator_oracle.json");
  REQUIRE(f.good());
  return nlohmann::json::parse(f);
}

estimation::KalmanBucySettings Settings(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& W,
                                        const Matrix& V, double dt) {
  estimation::KalmanBucySettings s;
  s.model = models::ContinuousLti(A, B, C, Matrix::Zero(C.rows(), B.cols()));
  s.process_noise = W;
  s.measurement_noise = V;
  s.sample_period = dt;
  for (int i = 0; i < C.rows(); ++i) s.measured.push_back(i);
  return s;
}

}  // namespace kalman_bucy_test

namespace estimation = uavmpc::estimation;  // (this file is compiled on its own: no unity batch)
namespace models = uavmpc::models;

TEST_CASE("estimation: the scalar Kalman-Bucy gain has its closed form", "[estimation]") {
  using kalman_bucy_test::Settings;
  // 2 a P − P²/V + W = 0  →  P = a V + sqrt(a² V² + W V),  L = P / V; stable and unstable a.
  for (double a : {-2.0, 0.5}) {
    const double W = 0.3, V = 0.02;
    const estimation::KalmanBucyObserver kb(Settings(uavmpc::Matrix::Constant(1, 1, a), uavmpc::Matrix::Ones(1, 1),
                                                     uavmpc::Matrix::Ones(1, 1), uavmpc::Matrix::Constant(1, 1, W),
                                                     uavmpc::Matrix::Constant(1, 1, V), 0.1));
    const double P = a * V + std::sqrt(a * a * V * V + W * V);
    CHECK(kb.covariance()(0, 0) == Approx(P).epsilon(1e-12));
    CHECK(kb.gain()(0, 0) == Approx(P / V).epsilon(1e-12));
    CHECK(kb.Phi()(0, 0) == Approx(std::exp((a - P / V) * 0.1)).epsilon(1e-12));
  }
}

TEST_CASE("estimation: the Kalman-Bucy gain and the per-sample Kalman gain agree with Octave's lqe and dlqe",
          "[estimation]") {
  using kalman_bucy_test::FromJson;
  const auto j = kalman_bucy_test::Oracle();
  const uavmpc::Matrix A = FromJson(j["A"]), C = FromJson(j["C"]), W = FromJson(j["W"]), V = FromJson(j["V"]);
  const double dt = j["dt"];
  const uavmpc::Matrix B = uavmpc::Matrix::Zero(4, 2);
  const estimation::KalmanBucyObserver kb(kalman_bucy_test::Settings(A, B, C, W, V, dt));
  const uavmpc::Matrix L = FromJson(j["lqe_L"]), P = FromJson(j["lqe_P"]);
  CHECK((kb.gain() - L).norm() <= 1e-8 * L.norm());
  CHECK((kb.covariance() - P).norm() <= 1e-8 * P.norm());
  CHECK(kb.care_residual() < 1e-10);
  // dlqe(Φ, I, C, Q_d, R): M = P Cᵀ (C P Cᵀ + R)⁻¹ with P the prior covariance: the discrete filter
  // with the per-sample Q_d.
  estimation::KalmanSettings ks;
  ks.model.Phi = FromJson(j["Phi"]);
  ks.model.Gamma = uavmpc::Matrix::Zero(4, 2);
  ks.model.C = C;
  ks.model.D = uavmpc::Matrix::Zero(2, 2);
  ks.process_noise = FromJson(j["Qd"]);
  ks.measurement_noise = FromJson(j["R"]);
  ks.measured = {0, 1};
  const estimation::KalmanFilter kf(ks);
  const uavmpc::Matrix M = FromJson(j["dlqe_M"]), Pd = FromJson(j["dlqe_P"]);
  CHECK((kf.steady_gain() - M).norm() <= 1e-8 * M.norm());
  CHECK((kf.steady_prior_covariance() - Pd).norm() <= 1e-8 * Pd.norm());
  // The same Φ from the tool's own ZOH.
  CHECK((models::DiscretizeZoh(models::ContinuousLti(A, B, C, uavmpc::Matrix::Zero(2, 2)), dt).Phi - ks.model.Phi)
            .norm() < 1e-13);
}

TEST_CASE("estimation: the sampled Kalman-Bucy observer is the observer ODE integrated with held inputs",
          "[estimation]") {
  // An independent integration: RK4 with 2000 steps per sample of dx̂/dt = A x̂ + B u + L (ȳ − C x̂)
  // with u_k and ȳ_k = y_k − D u_{k−1} held over [t_k, t_{k+1}], against Update over 50 samples.
  using kalman_bucy_test::FromJson;
  const auto j = kalman_bucy_test::Oracle();
  const uavmpc::Matrix A = FromJson(j["A"]), C = FromJson(j["C"]), W = FromJson(j["W"]), V = FromJson(j["V"]);
  const uavmpc::Matrix B{{0, 2.2582}, {-23.8289, 1.5015}, {-11.7532, -15.2855}, {0, 0}};
  const uavmpc::Matrix D{{0.1, 0}, {0, -0.2}};
  const double dt = 0.01;
  auto s = kalman_bucy_test::Settings(A, B, C, W, V, dt);
  s.model = models::ContinuousLti(A, B, C, D);
  s.initial_estimate = uavmpc::Vector{{0.1, -0.2, 0.05, 0.3}};
  estimation::KalmanBucyObserver kb(s);
  const uavmpc::Matrix& L = kb.gain();
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  uavmpc::Vector x = s.initial_estimate, u_prev = uavmpc::Vector::Zero(2), ybar(2);
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    const uavmpc::Vector y{{g(rng), g(rng)}}, u{{g(rng), g(rng)}};
    const uavmpc::Vector& xhat = kb.Update(y, u_prev);  // x̂(t_k)
    worst = std::max(worst, (xhat - x).cwiseAbs().maxCoeff());
    ybar = y - D * u_prev;
    auto f = [&](const uavmpc::Vector& z) -> uavmpc::Vector { return A * z + B * u + L * (ybar - C * z); };
    const int steps = 2000;
    const double h = dt / steps;
    for (int i = 0; i < steps; ++i) {
      const uavmpc::Vector k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    u_prev = u;
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("estimation: each estimator's steady-state linear model reproduces its updates", "[estimation]") {
  // η_k = G1 η_{k−1} + G2 u_{k−1} + G3 y_k, x̂ = the first n entries: the model the loop analysis
  // composes with the controller (analysis/estimated_loop.hpp), for both kinds and output disturbances.
  for (const std::string type : {"kalman", "kalman_bucy"}) {
    for (const bool disturbance : {false, true}) {
      INFO(type << (disturbance ? " with output disturbances" : ""));
      auto s = uavmpc::scenario::LoadScenarioFile(
          std::string(UAVMPC_SOURCE_DIR) + "/configs/trainer60_bank_lqr_kalman.yaml",
          {"estimator.type=" + type, std::string("estimator.output_disturbance=") + (disturbance ? "true" : "false"),
           type == "kalman_bucy" ? "estimator.measurement_noise=[3.0e-7, 1.0e-7]" : "estimator.mode=steady_state"});
      const auto est = uavmpc::scenario::BuildEstimator(s);
      REQUIRE(est != nullptr);
      const Eigen::Index q = 2, m = 2;
      const auto lm = est->SteadyStateModel(q);
      std::mt19937 rng(3);
      std::normal_distribution<double> g(0.0, 0.1);
      uavmpc::Vector eta = uavmpc::Vector::Zero(lm.G1.rows()), u_prev = uavmpc::Vector::Zero(m);
      est->Reset();
      double worst = 0.0;
      for (int k = 0; k < 40; ++k) {
        const uavmpc::Vector y{{g(rng), g(rng)}}, u{{g(rng), g(rng)}};
        const uavmpc::Vector& xhat = est->Update(y, u_prev);
        eta = lm.G1 * eta + lm.G2 * u_prev + lm.G3 * y;  // η_{−1} = 0 = x̂(0), u_{−1} = 0
        worst = std::max(worst, (xhat - eta.head(4)).cwiseAbs().maxCoeff());
        u_prev = u;
      }
      CHECK(worst < 1e-12);
      // The update allocates nothing.
      uavmpc::Vector y(2);
      uavmpc::testing::AllocationCounter counter;
      for (int k = 0; k < 10; ++k) est->Update(y.setConstant(0.01 * k), u_prev);
      CHECK(counter.Stop() == 0);
    }
  }
}

TEST_CASE("estimation: process noise per sample gives the filter of the equivalent intensity", "[estimation]") {
  // estimator.process_noise_per_sample: Q_d itself (the dlqe convention) instead of W; with the
  // Van Loan Q_d of W it must give the same filter as process_noise: W.
  const std::string path = std::string(UAVMPC_SOURCE_DIR) + "/configs/trainer60_bank_lqr_kalman.yaml";
  const auto s = uavmpc::scenario::LoadScenarioFile(path);
  const uavmpc::Matrix Qd =
      estimation::DiscretiseProcessNoise(s.plant.model.A, s.estimator.process_noise, s.simulation.sample_time);
  std::string rows;
  for (Eigen::Index r = 0; r < Qd.rows(); ++r) {
    rows += r ? ", [" : "[";
    for (Eigen::Index c = 0; c < Qd.cols(); ++c) rows += (c ? ", " : "") + fmt::format("{:.17g}", Qd(r, c));
    rows += "]";
  }
  std::string text = uavmpc::scenario::ReadScenarioText(path);
  const std::string line = "  process_noise: [0.05, 0.01, 0.01, 0]\n";
  REQUIRE(text.find(line) != std::string::npos);
  text.replace(text.find(line), line.size(), "  process_noise_per_sample: [" + rows + "]\n");
  const auto per_sample = uavmpc::scenario::LoadScenarioText(text, "per_sample.yaml");
  const auto a = std::dynamic_pointer_cast<estimation::KalmanFilter>(uavmpc::scenario::BuildEstimator(s));
  const auto b = std::dynamic_pointer_cast<estimation::KalmanFilter>(uavmpc::scenario::BuildEstimator(per_sample));
  REQUIRE(a != nullptr);
  REQUIRE(b != nullptr);
  CHECK((a->steady_gain() - b->steady_gain()).norm() <= 1e-12 * a->steady_gain().norm());
  // And the emitted scenario keeps the per-sample form.
  CHECK(uavmpc::scenario::ToYaml(per_sample).find("process_noise_per_sample") != std::string::npos);
  CHECK(uavmpc::scenario::ToYaml(per_sample).find("process_noise:") == std::string::npos);
}
