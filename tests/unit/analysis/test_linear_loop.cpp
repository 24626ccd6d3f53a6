// Linear loop analysis: the sampled plant with dead time, margins of loops with known answers,
// closed-loop poles against closed forms and against simulation, disk margins, and the DMC
// controller's linear model against the real controller.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>

#include "analysis/linear_loop.hpp"
#include "control/dmc/dmc_controller.hpp"
#include "core/constants.hpp"
#include "core/linalg.hpp"
#include "models/discretize.hpp"
#include "models/transfer_function.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"

using namespace uavmpc;
using namespace uavmpc::analysis;
using Approx = Catch::Detail::Approx;

namespace {

/// u = K (r − y): a static output-feedback controller (no states).
control::LinearControllerModel StaticGain(double K, double dt) {
  control::LinearControllerModel c;
  c.A = Matrix::Zero(0, 0);
  c.By = Matrix::Zero(0, 1);
  c.Br = Matrix::Zero(0, 1);
  c.C = Matrix::Zero(1, 0);
  c.Dy = Matrix::Constant(1, 1, -K);
  c.Dr = Matrix::Constant(1, 1, K);
  c.sample_period = dt;
  return c;
}

/// Spectral radius of the loop closed through the complex gain f: A_L + f B_L (−C_L).
double RadiusWithGain(const SisoDiscrete& L, Complex f) {
  const Eigen::MatrixXcd A = L.A.cast<Complex>() - f * (L.B * L.C).cast<Complex>();
  return Eigen::ComplexEigenSolver<Eigen::MatrixXcd>(A).eigenvalues().cwiseAbs().maxCoeff();
}

std::string Config(const char* name) { return std::string(UAVMPC_SOURCE_DIR) + "/configs/" + name; }
}  // namespace

TEST_CASE("Sampled plant: ZOH with a fractional dead time reproduces the exact step response", "[analysis][linear]") {
  // G = 2/(0.3 s + 1) e^{−0.25 s} at Δt = 0.1: 2 whole samples + 0.05 s by the modified ZOH. The
  // step response of the sampled model must equal StepResponseCoefficients (independent code).
  const auto G = models::ToStateSpace({{2.0}, {0.3, 1.0}, 0.0});
  for (double theta : {0.0, 0.1, 0.25, 0.37}) {
    const auto sp = SamplePlant(G, {theta}, 0.1);
    const auto S = models::StepResponseCoefficients(G, 0.1, 30, {theta});
    Vector x = Vector::Zero(sp.Phi.rows());
    for (int k = 1; k <= 30; ++k) {
      x = sp.Phi * x + sp.Gamma * Vector::Ones(1);
      CHECK((sp.C * x)(0) == Approx(S[static_cast<std::size_t>(k - 1)](0, 0)).margin(1e-13));
    }
  }
  const auto sp = SamplePlant(G, {0.25}, 0.1);
  CHECK(sp.whole_sample_delays[0] == 2);
  CHECK(sp.fractional_delays[0] == Approx(0.05));
  CHECK(sp.Phi.rows() == 1 + 3);  // x plus u(k−1), u(k−2), u(k−3)
}

TEST_CASE("Closed-loop pole of a first-order plant under a static gain", "[analysis][linear]") {
  // x⁺ = φ x + (1 − φ) u, u = −K y: z = φ − K (1 − φ), φ = e^{−Δt/T}.
  const double T = 0.5, dt = 0.1, K = 2.0;
  const auto sp = SamplePlant(models::ToStateSpace({{1.0}, {T, 1.0}, 0.0}), {}, dt);
  const auto modes = ClosedLoopModes(sp, StaticGain(K, dt));
  REQUIRE(modes.size() == 1);
  const double phi = std::exp(-dt / T), z = phi - K * (1 - phi);
  CHECK(modes[0].z.real() == Approx(z).epsilon(1e-13));
  CHECK(modes[0].z.imag() == 0.0);
  CHECK(modes[0].s.real() == Approx(std::log(z) / dt).epsilon(1e-12));
  CHECK(modes[0].time_constant == Approx(-dt / std::log(z)).epsilon(1e-12));
  CHECK(modes[0].damping == Approx(1.0));
  // A negative real z maps to Im s = π/Δt (MATLAB damp).
  const auto neg = ModeOfDiscretePole(Complex(-0.5, 0.0), dt);
  CHECK(neg.s.imag() == Approx(kPi / dt));
  CHECK(neg.natural_frequency == Approx(std::abs(Complex(std::log(0.5), kPi)) / dt));
  CHECK(ModeOfDiscretePole(Complex(0.0, 0.0), dt).at_origin);
  const auto unstable = ModeOfDiscretePole(Complex(1.2, 0.0), dt);
  CHECK_FALSE(unstable.stable);
  CHECK(unstable.time_to_half_or_double == Approx(std::log(2.0) * dt / std::log(1.2)));
}

TEST_CASE("Margins of K/(s(s+1)) under a pure gain, against an independent sweep and the closed loop",
          "[analysis][margins]") {
  const double dt = 0.1;
  for (double K : {0.5, 1.0, 3.0}) {
    const auto sp = SamplePlant(models::ToStateSpace({{1.0}, {1.0, 1.0, 0.0}, 0.0}), {}, dt);
    const auto ctrl = StaticGain(K, dt);
    const auto L = BreakLoopAtInput(sp, ctrl, 0);
    const auto m = ComputeMargins(L, ClosedLoopMatrix(sp, ctrl));
    REQUIRE(m.closed_loop_stable);
    // Independent: the ZOH transfer function in closed form, swept on a fine linear grid.
    const double a = std::exp(-dt), b1 = dt - 1 + a, b2 = 1 - a - dt * a;
    auto P = [&](double w) {
      const Complex z = std::polar(1.0, w * dt);
      return K * (b1 * z + b2) / ((z - 1.0) * (z - a));
    };
    double gm = 0, wg = 0, pm = 0, wp = 0;
    const int n = 200000;
    for (int i = 1; i < n; ++i) {
      const double w0 = kPi / dt * i / n, w1 = kPi / dt * (i + 1) / n;
      const Complex p0 = P(w0), p1 = P(w1);
      if ((p0.imag() < 0) != (p1.imag() < 0) && p0.real() < 0) {
        const double s = p0.imag() / (p0.imag() - p1.imag());
        wg = w0 + s * (w1 - w0);
        gm = 1.0 / std::abs(P(wg));
      }
      if ((std::abs(p0) > 1) != (std::abs(p1) > 1)) {
        const double s = (std::abs(p0) - 1) / (std::abs(p0) - std::abs(p1));
        wp = w0 + s * (w1 - w0);
        pm = 180.0 + std::arg(P(wp)) * 180 / kPi;
      }
    }
    if (gm == 0) {  // no interior phase crossing: the −180° point is at the Nyquist frequency
      wg = kPi / dt;
      gm = 1.0 / std::abs(P(wg));
    }
    CHECK(m.gain_margin == Approx(gm).epsilon(1e-6));
    CHECK(m.gain_margin_frequency == Approx(wg).epsilon(1e-5));
    CHECK(m.phase_margin == Approx(pm).epsilon(1e-6));
    CHECK(m.phase_margin_frequency == Approx(wp).epsilon(1e-6));
    // The closed loop is on the stability boundary at gain GM and at phase lag PM.
    CHECK(RadiusWithGain(L, m.gain_margin) == Approx(1.0).epsilon(1e-9));
    CHECK(RadiusWithGain(L, m.gain_margin * 0.999) < 1.0);
    CHECK(RadiusWithGain(L, m.gain_margin * 1.001) > 1.0);
    CHECK(RadiusWithGain(L, std::polar(1.0, -m.phase_margin * kPi / 180)) == Approx(1.0).epsilon(1e-9));
    // Delay margin: a whole-sample delay below it keeps the loop stable, the next one does not.
    const int below = static_cast<int>(std::floor(m.delay_margin_samples));
    for (int d : {below, below + 1}) {
      const auto spd = SamplePlant(models::ToStateSpace({{1.0}, {1.0, 1.0, 0.0}, 0.0}), {d * dt}, dt);
      const double rho = SortedEigenvalues(ClosedLoopMatrix(spd, ctrl)).cwiseAbs().maxCoeff();
      if (d == below)
        CHECK(rho < 1.0);
      else
        CHECK(rho > 1.0);
    }
    CHECK(m.delay_margin == Approx(m.phase_margin * kPi / 180 / m.phase_margin_frequency).epsilon(1e-12));
    // Sensitivity peak against the sweep.
    double ms = 0;
    for (int i = 1; i <= n; ++i) ms = std::max(ms, 1.0 / std::abs(1.0 + P(kPi / dt * i / n)));
    CHECK(m.sensitivity_peak == Approx(ms).epsilon(1e-6));
    CHECK(m.sensitivity_peak >= 1.0 / (1.0 - 1.0 / m.gain_margin) - 1e-9);  // M_s ≥ GM/(GM−1)
  }
}

TEST_CASE("Disk margin: every gain in the disk keeps the loop stable, a slightly larger disk does not",
          "[analysis][margins]") {
  const double dt = 0.1;
  const auto sp = SamplePlant(models::ToStateSpace({{1.0}, {1.0, 1.0, 0.0}, 0.0}), {}, dt);
  const auto ctrl = StaticGain(1.5, dt);
  const auto L = BreakLoopAtInput(sp, ctrl, 0);
  const auto m = ComputeMargins(L, ClosedLoopMatrix(sp, ctrl));
  REQUIRE(m.disk_alpha > 0);
  for (int i = 0; i < 720; ++i) {
    const Complex delta = std::polar(m.disk_alpha * (1 - 1e-6), 2 * kPi * i / 720);
    CHECK(RadiusWithGain(L, (1.0 + 0.5 * delta) / (1.0 - 0.5 * delta)) < 1.0);
  }
  // The destabilising perturbation at the peak frequency has |δ| = α.
  const Complex f = -1.0 / FrequencyResponse(L).At(m.disk_frequency);
  const Complex delta = 2.0 * (f - 1.0) / (f + 1.0);
  CHECK(std::abs(delta) == Approx(m.disk_alpha).epsilon(1e-8));
  CHECK(RadiusWithGain(L, f) == Approx(1.0).epsilon(1e-9));
  // The disk is inside the classical margins.
  CHECK(m.disk_gain_high <= m.gain_margin);
  CHECK(m.disk_phase <= m.phase_margin);
  CHECK(m.disk_phase == Approx(2 * std::atan(m.disk_alpha / 2) * 180 / kPi));
}

TEST_CASE("Eigenvalues: a nilpotent shift register gives exact zeros, not a ring of radius eps^(1/n)",
          "[analysis][linear]") {
  // Companion-like: a 60-step shift register with output feedback into a stable first-order state.
  const Index n = 60;
  Matrix A = Matrix::Zero(n + 1, n + 1);
  for (Index i = 0; i + 1 < n; ++i) A(i, i + 1) = 1.0;
  A.row(n - 1).head(n).setConstant(0.0);
  A(n, n) = 0.5;
  A.col(n).head(n).setConstant(0.3);  // coupling that does not change the spectrum (block triangular)
  // Hide the structure by an orthogonal similarity (the spectrum is unchanged).
  Matrix M(n + 1, n + 1);
  for (Index i = 0; i <= n; ++i)
    for (Index j = 0; j <= n; ++j) M(i, j) = std::sin(7.0 * i + 3.0 * j + 1.0);
  const Matrix Q = Eigen::HouseholderQR<Matrix>(M).householderQ();
  A = Q * A * Q.transpose();
  Index zeros = 0;
  const auto e = Eigenvalues(A, &zeros);
  CHECK(zeros == n);
  // Plain QR scatters them: the reason for the deflation.
  CHECK((linalg::Eigenvalues(A).cwiseAbs().array() > 0.1).count() > 10);
  CHECK(SortedEigenvalues(A)(0).real() == Approx(0.5).epsilon(1e-9));  // the documented deflation tolerance
  CHECK(SortedEigenvalues(A).tail(n).cwiseAbs().maxCoeff() == 0.0);
  (void)e;
}

TEST_CASE("DMC Linearize() reproduces the real controller's moves to 1e-12", "[analysis][dmc]") {
  struct Case {
    const char* config;
    std::vector<std::string> overrides;
  };
  const std::vector<Case> cases{
      {"paper_fig4.yaml", {}},
      {"paper_fig4.yaml", {"controller.preview=false"}},
      {"paper_fig4.yaml",
       {"controller.estimator.noise_filter_time_constant=0.2", "controller.estimator.disturbance_time_constant=0.5"}},
      {"paper_fig4.yaml", {"controller.integrating_outputs=[p]", "controller.control_horizon=[1, 3, 4]"}},
      {"roll_rate_model_mismatch.yaml", {}},
  };
  for (const auto& c : cases) {
    INFO(c.config);
    const auto s = scenario::LoadScenarioFile(Config(c.config), c.overrides);
    control::DmcController dmc(scenario::BuildDmcModel(s), scenario::BuildDmcSettings(s));
    REQUIRE_FALSE(dmc.design().has_constraints);
    const auto lin = dmc.Linearize();
    REQUIRE(lin);
    const Index ny = dmc.num_outputs();
    Vector xi = Vector::Zero(lin->A.rows());  // Y = 0 (initial output 0), u_prev = 0
    const Vector r = Vector::Constant(ny, 5.0);
    const Matrix preview = r.replicate(1, 1 + dmc.preview_length());
    const Vector none(static_cast<Index>(dmc.design().nd));
    for (int k = 0; k < 80; ++k) {
      const Vector y = Vector::Constant(ny, 5.0 * (1 - std::exp(-0.3 * k)) + 0.4 * std::sin(1.3 * k));
      const Vector u_lin = lin->C * xi + lin->Dy * y + lin->Dr * r;
      const Vector& u = dmc.Step(y, preview, Vector::Zero(none.size()));
      CHECK((u - u_lin).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, u.cwiseAbs().maxCoeff()));
      xi = lin->A * xi + lin->By * y + lin->Br * r;
    }
  }
}

TEST_CASE("Paper Fig. 4: the closed-loop poles of the DMC loop are the decay seen in simulation", "[analysis][dmc]") {
  const auto s = scenario::LoadScenarioFile(Config("paper_fig4.yaml"));
  auto setup = scenario::BuildRun(s);
  const auto lin = setup.controller->Linearize();
  REQUIRE(lin);
  const auto& pm = setup.plant;
  const auto sp = SamplePlant(pm.model, pm.input_delays, s.simulation.sample_time);
  const auto modes = ClosedLoopModes(sp, *lin);
  // Everything but one conjugate pair is dead-beat (the prediction is a shift register).
  REQUIRE(modes.size() == 62);
  REQUIRE_FALSE(modes[0].at_origin);
  REQUIRE_FALSE(modes[1].at_origin);
  for (std::size_t i = 2; i < modes.size(); ++i) CHECK(modes[i].at_origin);
  const Complex z = modes[0].z;
  CHECK(std::abs(z) < 1.0);
  // The simulated tracking error e_k = r − y_k obeys the pair's recurrence
  // e_{k+2} = 2 Re z · e_{k+1} − |z|² e_k once the first moves are made.
  const auto result = sim::Simulate(setup.plant, *setup.controller, setup.references, setup.disturbances,
                                    setup.measured, setup.names, setup.settings);
  const Vector y = result.trace.Column("y_p");
  auto e = [&](Index k) { return 5.0 - y(k); };
  // Tolerance: 1e-9 relative, plus 1e-9 absolute for CVODE's global error on y ≈ 5 (rtol 1e-11).
  for (Index k = 2; k < 12; ++k) {
    const double predicted = 2 * z.real() * e(k + 1) - std::norm(z) * e(k);
    CHECK(e(k + 2) == Approx(predicted).margin(1e-9 * std::abs(e(k)) + 1e-9));
  }
  // And the margins of that loop are finite and sensible.
  const auto m = ComputeMargins(BreakLoopAtInput(sp, *lin, 0), ClosedLoopMatrix(sp, *lin));
  CHECK(m.closed_loop_stable);
  CHECK(m.gain_margin > 1.0);
  CHECK(m.phase_margin > 0.0);
  CHECK(RadiusWithGain(BreakLoopAtInput(sp, *lin, 0), m.gain_margin) == Approx(1.0).epsilon(1e-8));
  CHECK(RadiusWithGain(BreakLoopAtInput(sp, *lin, 0), std::polar(1.0, -m.phase_margin * kPi / 180)) ==
        Approx(1.0).epsilon(1e-8));
}

TEST_CASE("A loop broken at one input of a MIMO plant keeps the other loop closed", "[analysis][margins]") {
  // Two decoupled first-order plants under a diagonal static gain: loop i sees only its own plant,
  // so its margins equal the SISO ones; coupling the second loop changes the first loop's transfer.
  const double dt = 0.05;
  Matrix A(2, 2), B(2, 2), C = Matrix::Identity(2, 2);
  A << -1, 0, 0, -2;
  B << 1, 0, 0, 2;
  const models::ContinuousLti plant(A, B, C, Matrix::Zero(2, 2));
  control::LinearControllerModel c = StaticGain(0, dt);
  c.By = Matrix::Zero(0, 2);
  c.Br = Matrix::Zero(0, 2);
  c.C = Matrix::Zero(2, 0);
  c.Dy = -Matrix::Identity(2, 2) * 4.0;
  c.Dr = Matrix::Identity(2, 2) * 4.0;
  const auto sp = SamplePlant(plant, {}, dt);
  const auto L0 = BreakLoopAtInput(sp, c, 0);
  const auto siso = SamplePlant(
      models::ContinuousLti(A.topLeftCorner(1, 1), B.topLeftCorner(1, 1), C.topLeftCorner(1, 1), Matrix::Zero(1, 1)),
      {}, dt);
  const auto Ls = BreakLoopAtInput(siso, StaticGain(4.0, dt), 0);
  for (double w : {0.1, 1.0, 10.0, 50.0})
    CHECK(std::abs(FrequencyResponse(L0).At(w) - FrequencyResponse(Ls).At(w)) < 1e-12);
}
