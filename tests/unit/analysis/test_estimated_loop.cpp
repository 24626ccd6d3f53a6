// The linear loop of a full-state controller on the Kalman estimate: separation principle.
#include <catch2/catch.hpp>
#include <string>

#include "analysis/estimated_loop.hpp"
#include "analysis/linear_loop.hpp"
#include "control/lq/lq_design.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;

TEST_CASE("LQR on the Kalman estimate: closed-loop poles are the regulator's and the filter's (separation)",
          "[estimated_loop]") {
  const auto s = scenario::LoadScenarioFile(std::string(UAVMPC_SOURCE_DIR) + "/configs/trainer60_bank_lqr_kalman.yaml");
  auto setup = scenario::BuildRun(s);
  const auto lin = setup.controller->Linearize();
  REQUIRE(lin);
  const auto& kf = dynamic_cast<const estimation::KalmanFilter&>(*setup.settings.estimator);
  const auto composite = analysis::ComposeWithEstimator(*lin, kf, 2);
  CHECK_FALSE(composite.feeds_back_state);
  const auto plant = scenario::ToLti(s.plant.model).model;
  const auto eig =
      control::lq::Eigenvalues(analysis::ClosedLoopMatrix(analysis::SamplePlant(plant, {0.0, 0.0}, 0.01), composite));
  const auto c = scenario::BuildLqSettings(s);
  auto expected = control::lq::Eigenvalues(c.model.Phi - c.model.Gamma * c.K);
  const Matrix Ae = (Matrix::Identity(4, 4) - kf.steady_gain() * kf.C()) * kf.Phi();
  for (const auto& z : control::lq::Eigenvalues(Ae)) expected.push_back(z);
  for (const auto& z : expected) {
    double best = 1e300;
    for (const auto& w : eig) best = std::min(best, std::abs(w - z));
    INFO("expected eigenvalue " << z);
    CHECK(best < 1e-7);
  }
}
