// Tests for lib/ode/cvode_integrator: every expected value comes from a closed form (matrix
// exponential zero-order hold, explicit scalar solutions), never from the integrator itself.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/linalg.hpp"
#include "ode/cvode_integrator.hpp"

namespace {

namespace linalg = uavmpc::linalg;
using uavmpc::Index;
using uavmpc::Matrix;
using uavmpc::Vector;
using uavmpc::ode::CvodeIntegrator;
using uavmpc::ode::IntegratorSettings;
using uavmpc::ode::Method;
using uavmpc::ode::OdeSystem;

/// ẋ = A x + B u with u held constant (set_input); records every evaluation time.
class LtiSystem : public OdeSystem {
 public:
  LtiSystem(Matrix a, Matrix b, bool analytic_jacobian)
      : a_(std::move(a)), b_(std::move(b)), u_(Vector::Zero(b_.cols())), analytic_jacobian_(analytic_jacobian) {}
  int dimension() const override { return static_cast<int>(a_.rows()); }
  void Derivative(double t, const double* x, double* xdot) override {
    ++derivative_calls;
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
    Eigen::Map<const Vector> xm(x, a_.rows());
    Eigen::Map<Vector> xdotm(xdot, a_.rows());
    xdotm.noalias() = a_ * xm;
    xdotm.noalias() += b_ * u_;
  }
  bool has_jacobian() const override { return analytic_jacobian_; }
  void Jacobian(double /*t*/, const double* /*x*/, double* jacobian) override {
    ++jacobian_calls;
    Eigen::Map<Matrix>(jacobian, a_.rows(), a_.cols()) = a_;
  }
  void set_input(const Vector& u) { u_ = u; }
  void ResetWindow() {
    t_min = std::numeric_limits<double>::infinity();
    t_max = -std::numeric_limits<double>::infinity();
  }
  const Matrix& a() const { return a_; }
  const Matrix& b() const { return b_; }

  long derivative_calls = 0;
  long jacobian_calls = 0;
  double t_min = std::numeric_limits<double>::infinity();
  double t_max = -std::numeric_limits<double>::infinity();

 private:
  Matrix a_, b_;
  Vector u_;
  bool analytic_jacobian_;
};

/// ẋ = r x (1 − x/K): x(t) = K x0 e^{r(t−t0)} / (K + x0 (e^{r(t−t0)} − 1)).
class LogisticSystem : public OdeSystem {
 public:
  LogisticSystem(double r, double k, bool analytic_jacobian) : r_(r), k_(k), analytic_jacobian_(analytic_jacobian) {}
  int dimension() const override { return 1; }
  void Derivative(double /*t*/, const double* x, double* xdot) override { xdot[0] = r_ * x[0] * (1.0 - x[0] / k_); }
  bool has_jacobian() const override { return analytic_jacobian_; }
  void Jacobian(double /*t*/, const double* x, double* jacobian) override {
    jacobian[0] = r_ * (1.0 - 2.0 * x[0] / k_);
  }
  double Exact(double x0, double t0, double t) const {
    const double e = std::exp(r_ * (t - t0));
    return k_ * x0 * e / (k_ + x0 * (e - 1.0));
  }

 private:
  double r_, k_;
  bool analytic_jacobian_;
};

/// ẋ = −x + sin t: x(t) = (x0 + 1/2) e^{−t} − (cos t − sin t)/2 for x(0) = x0.
class ForcedDecaySystem : public OdeSystem {
 public:
  int dimension() const override { return 1; }
  void Derivative(double t, const double* x, double* xdot) override { xdot[0] = -x[0] + std::sin(t); }
  static double Exact(double x0, double t) { return (x0 + 0.5) * std::exp(-t) + 0.5 * (std::sin(t) - std::cos(t)); }
};

/// Scalar Riccati ODE ṗ = −(q + 2 a p − s p²), integrated backwards from p(T).
class RiccatiSystem : public OdeSystem {
 public:
  RiccatiSystem(double a, double s, double q) : a_(a), s_(s), q_(q) {}
  int dimension() const override { return 1; }
  void Derivative(double /*t*/, const double* p, double* pdot) override {
    pdot[0] = -(q_ + 2.0 * a_ * p[0] - s_ * p[0] * p[0]);
  }
  bool has_jacobian() const override { return true; }
  void Jacobian(double /*t*/, const double* p, double* jacobian) override {
    jacobian[0] = -(2.0 * a_ - 2.0 * s_ * p[0]);
  }

 private:
  double a_, s_, q_;
};

/// A static system (no states): the integrator must never call it.
class StaticSystem : public OdeSystem {
 public:
  int dimension() const override { return 0; }
  void Derivative(double /*t*/, const double* /*x*/, double* /*xdot*/) override { ++calls; }
  long calls = 0;
};

/// ẋ = −x, but Derivative throws or returns NaN on request.
class FaultySystem : public OdeSystem {
 public:
  enum class Fault { kNone, kThrow, kNan };
  int dimension() const override { return 2; }
  void Derivative(double t, const double* x, double* xdot) override {
    if (fault == Fault::kThrow && t > 0.5) {
      throw std::domain_error("faulty system: thrown on purpose");
    }
    xdot[0] = -x[0];
    xdot[1] = (fault == Fault::kNan && t > 0.5) ? std::numeric_limits<double>::quiet_NaN() : -2.0 * x[1];
  }
  Fault fault = Fault::kNone;
};

/// [Φ Γ; 0 I] = exp([A B; 0 0] Δt).
std::pair<Matrix, Matrix> ZeroOrderHold(const Matrix& a, const Matrix& b, double dt) {
  const Index n = a.rows();
  const Index m = b.cols();
  Matrix augmented = Matrix::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = a * dt;
  augmented.topRightCorner(n, m) = b * dt;
  const Matrix e = linalg::Expm(augmented);
  return {e.topLeftCorner(n, n), e.topRightCorner(n, m)};
}

Vector InputAt(int k, Index m) {
  Vector u(m);
  for (Index j = 0; j < m; ++j) {
    u[j] = std::sin(0.9 * k + 1.7 * static_cast<double>(j)) + 0.5 * std::cos(1.3 * k * (1.0 + static_cast<double>(j)));
  }
  return u;
}

struct LtiCase {
  const char* name;
  Matrix a;
  Matrix b;
  Vector x0;
};

std::vector<LtiCase> LtiCases() {
  std::vector<LtiCase> cases;
  {
    Matrix a(3, 3);  // eigenvalues −1 ± 2i, −3
    a << -1.0, 2.0, 0.0, -2.0, -1.0, 0.5, 0.0, 0.0, -3.0;
    Matrix b(3, 2);
    b << 0.0, 0.0, 1.0, 0.0, 0.0, 1.0;
    Vector x0(3);
    x0 << 1.0, -0.5, 2.0;
    cases.push_back({"stable 3-state", a, b, x0});
  }
  {
    const double omega = 5.0, zeta = 0.01;  // ~5 lightly damped periods over 6 s
    Matrix a(2, 2);
    a << 0.0, 1.0, -omega * omega, -2.0 * zeta * omega;
    Matrix b(2, 1);
    b << 0.0, omega * omega;
    Vector x0(2);
    x0 << 0.3, 0.0;
    cases.push_back({"lightly damped oscillator", a, b, x0});
  }
  {
    Matrix a(3, 3);  // companion form of s³ + 0.5 s² + 0.1 s − 0.6: one real eigenvalue ≈ +0.69
    a << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.6, -0.1, -0.5;
    Matrix b(3, 1);
    b << 0.0, 0.0, 1.0;
    Vector x0(3);
    x0 << 0.1, 0.0, -0.2;
    cases.push_back({"unstable 3-state", a, b, x0});
  }
  return cases;
}

double RelativeError(const Vector& x, const Vector& exact) { return (x - exact).norm() / exact.norm(); }

bool Close(const Vector& x, const Vector& exact, double rel, double abs = 1e-12) {
  return (x - exact).norm() <= rel * exact.norm() + abs;
}

IntegratorSettings WithMethod(Method method) {
  IntegratorSettings settings;
  settings.method = method;
  return settings;
}

}  // namespace

TEST_CASE("ode: method names", "[ode]") {
  CHECK(std::string(uavmpc::ode::ToString(Method::kBdf)) == "bdf");
  CHECK(std::string(uavmpc::ode::ToString(Method::kAdams)) == "adams");
}

// The plant between two controller samples: u_k held on [t_k, t_{k+1}], Reset at every jump.
// Two comparisons at every sample:
//  * one-sample map: x_{k+1} vs Φ x_k + Γ u_k from the integrator's own x_k (the integrator error
//    made over one held sample — what the simulator adds to an exact ZOH discretisation);
//  * trajectory: x_k vs the exact ZOH recursion from x_0 (one-sample errors accumulate, so the
//    bound grows with k; relative to the largest ‖x‖ so far, as oscillator errors are phase errors).
// CVODE's tolerances bound the *local* error per internal step; BDF takes ~50 steps per restarted
// 0.1 s sample here, so at rtol = 1e-10 its one-sample error reached ~6e-9 (1.6e-9 stable, 5.7e-9
// oscillator, 1.2e-9 unstable). That is why the defaults are rtol = 1e-11, atol = 1e-13: the
// requirement is 1e-9 relative at the default tolerances, for both methods, and at rtol = 1e-12.
TEST_CASE("ode: piecewise-constant input matches the exact zero-order-hold solution", "[ode]") {
  const double dt = 0.1;
  const int samples = 60;
  IntegratorSettings tight;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance = 1e-14;
  for (const LtiCase& lti : LtiCases()) {
    const auto [phi, gamma] = ZeroOrderHold(lti.a, lti.b, dt);
    for (bool tight_tolerances : {false, true}) {
      for (Method method : {Method::kBdf, Method::kAdams}) {
        for (bool analytic_jacobian : {false, true}) {
          IntegratorSettings settings = tight_tolerances ? tight : IntegratorSettings{};
          settings.method = method;
          const double one_sample_bound = 1e-9;
          INFO(lti.name << ", " << uavmpc::ode::ToString(method) << (analytic_jacobian ? ", analytic" : ", DQ")
                        << " Jacobian, rtol = " << settings.relative_tolerance);
          LtiSystem system(lti.a, lti.b, analytic_jacobian);
          CvodeIntegrator integrator(system, settings);
          Vector x_exact = lti.x0;
          Vector x = lti.x0;
          double worst_one_sample = 0.0;
          double trajectory_scale = x_exact.norm();  // largest ‖x_exact‖ so far (oscillator: its amplitude)
          bool stayed_in_sample = true;
          for (int k = 0; k < samples; ++k) {
            const double t_k = k * dt;
            const double t_next = (k + 1) * dt;
            const Vector u = InputAt(k, lti.b.cols());
            const Vector x_one_sample = phi * x + gamma * u;
            x_exact = phi * x_exact + gamma * u;
            system.set_input(u);
            integrator.Reset(t_k, x);
            system.ResetWindow();
            x = integrator.AdvanceTo(t_next);
            REQUIRE(integrator.time() == t_next);
            // u_k may only act on [t_k, t_{k+1}]: CVODE must never evaluate f beyond the stop time.
            stayed_in_sample = stayed_in_sample && system.t_min >= t_k && system.t_max <= t_next;
            worst_one_sample = std::max(worst_one_sample, RelativeError(x, x_one_sample));
            INFO("sample " << k + 1 << ": x = " << x.transpose() << ", one-sample exact = " << x_one_sample.transpose()
                           << ", trajectory exact = " << x_exact.transpose());
            REQUIRE(Close(x, x_one_sample, one_sample_bound));
            trajectory_scale = std::max(trajectory_scale, x_exact.norm());
            REQUIRE((x - x_exact).norm() <= (k + 1) * one_sample_bound * trajectory_scale + 1e-12);
          }
          INFO("worst one-sample relative error " << worst_one_sample);
          CHECK(stayed_in_sample);
          CHECK(integrator.stats().reinitialisations == samples - 1);
          if (method == Method::kBdf && analytic_jacobian) {
            CHECK(system.jacobian_calls == integrator.stats().jacobian_evaluations);
            CHECK(system.jacobian_calls > 0);
          } else {
            CHECK(system.jacobian_calls == 0);
          }
        }
      }
    }
  }
}

TEST_CASE("ode: forced scalar decay and logistic growth match closed forms", "[ode]") {
  SECTION("x' = -x + sin t over many consecutive calls") {
    for (Method method : {Method::kBdf, Method::kAdams}) {
      INFO(uavmpc::ode::ToString(method));
      ForcedDecaySystem system;
      CvodeIntegrator integrator(system, WithMethod(method));
      const double x0 = 2.0;
      integrator.Reset(0.0, Vector::Constant(1, x0));
      for (int i = 1; i <= 40; ++i) {
        const double t = 0.25 * i;
        const double x = integrator.AdvanceTo(t)[0];
        const double exact = ForcedDecaySystem::Exact(x0, t);
        INFO("t = " << t);
        REQUIRE(std::abs(x - exact) <= 1e-8);  // the solution is O(1) and crosses zero: absolute bound
      }
      CHECK(integrator.stats().reinitialisations == 0);
    }
  }
  SECTION("logistic growth through the inflection point") {
    for (Method method : {Method::kBdf, Method::kAdams}) {
      for (bool analytic_jacobian : {false, true}) {
        INFO(uavmpc::ode::ToString(method) << (analytic_jacobian ? ", analytic" : ", DQ") << " Jacobian");
        LogisticSystem system(1.5, 2.0, analytic_jacobian);
        CvodeIntegrator integrator(system, WithMethod(method));
        integrator.Reset(0.0, Vector::Constant(1, 0.1));
        for (double t : {0.5, 1.0, 2.0, 3.0, 5.0, 8.0}) {
          const double x = integrator.AdvanceTo(t)[0];
          const double exact = system.Exact(0.1, 0.0, t);
          INFO("t = " << t);
          REQUIRE(std::abs(x - exact) <= 1e-8 * std::abs(exact) + 1e-12);
        }
      }
    }
  }
}

TEST_CASE("ode: backwards integration", "[ode]") {
  SECTION("x' = a x from t = 1 down to 0") {
    for (Method method : {Method::kBdf, Method::kAdams}) {
      INFO(uavmpc::ode::ToString(method));
      const double a = 1.3;
      LtiSystem system(Matrix::Constant(1, 1, a), Matrix::Zero(1, 1), false);
      CvodeIntegrator integrator(system, WithMethod(method));
      const double x1 = 3.0;
      integrator.Reset(1.0, Vector::Constant(1, x1));
      for (double t : {0.75, 0.5, 0.25, 0.0}) {
        system.ResetWindow();
        const double x = integrator.AdvanceTo(t)[0];
        REQUIRE(integrator.time() == t);
        CHECK(system.t_min >= t);  // never evaluated below the (backward) stop time
        const double exact = x1 * std::exp(a * (t - 1.0));
        INFO("t = " << t);
        REQUIRE(std::abs(x - exact) <= 1e-8 * std::abs(exact) + 1e-12);
      }
      CHECK(integrator.stats().last_step_size < 0.0);
      CHECK(integrator.stats().reinitialisations == 0);
    }
  }
  SECTION("2-state system backwards against the matrix exponential") {
    Matrix a(2, 2);
    a << -0.5, 2.0, -2.0, -0.5;
    LtiSystem system(a, Matrix::Zero(2, 1), true);
    CvodeIntegrator integrator(system, IntegratorSettings{});
    Vector x_final(2);
    x_final << 1.0, -1.0;
    integrator.Reset(4.0, x_final);
    const Vector x = integrator.AdvanceTo(0.0);
    const Vector exact = linalg::Expm(a * -4.0) * x_final;
    CHECK(Close(x, exact, 1e-8));
  }
  SECTION("scalar Riccati equation backwards from p(T) = 0") {
    // −ṗ = q + 2 a p − s p², p(T) = 0  ⇒  p(t) = q sinh(β τ) / (β cosh(β τ) − a sinh(β τ)),
    // τ = T − t, β = √(a² + s q); p → (a + β)/s (the algebraic Riccati solution) as τ → ∞.
    const double a = 1.0, s = 1.0, q = 2.0, big_t = 5.0;
    const double beta = std::sqrt(a * a + s * q);
    RiccatiSystem system(a, s, q);
    for (Method method : {Method::kBdf, Method::kAdams}) {
      INFO(uavmpc::ode::ToString(method));
      CvodeIntegrator integrator(system, WithMethod(method));
      integrator.Reset(big_t, Vector::Zero(1));
      for (double t : {4.9, 4.5, 4.0, 3.0, 1.0, 0.0}) {
        const double tau = big_t - t;
        const double exact = q * std::sinh(beta * tau) / (beta * std::cosh(beta * tau) - a * std::sinh(beta * tau));
        const double p = integrator.AdvanceTo(t)[0];
        INFO("t = " << t);
        REQUIRE(integrator.time() == t);
        REQUIRE(std::abs(p - exact) <= 1e-8 * std::abs(exact) + 1e-12);
      }
      CHECK(std::abs(integrator.state()[0] - (a + beta) / s) < 1e-6);
      CHECK(integrator.stats().last_step_size < 0.0);
    }
  }
  SECTION("reversing direction without Reset re-initialises at the current point") {
    ForcedDecaySystem system;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    integrator.Reset(0.0, Vector::Constant(1, 2.0));
    const double x2 = integrator.AdvanceTo(2.0)[0];
    CHECK(std::abs(x2 - ForcedDecaySystem::Exact(2.0, 2.0)) < 1e-8);
    const double x1 = integrator.AdvanceTo(1.0)[0];
    CHECK(integrator.stats().reinitialisations == 1);
    CHECK(std::abs(x1 - ForcedDecaySystem::Exact(2.0, 1.0)) < 1e-8);
    const double x3 = integrator.AdvanceTo(3.0)[0];
    CHECK(integrator.stats().reinitialisations == 2);
    CHECK(std::abs(x3 - ForcedDecaySystem::Exact(2.0, 3.0)) < 1e-8);
  }
}

TEST_CASE("ode: the integrator stops exactly at the requested time", "[ode]") {
  for (Method method : {Method::kBdf, Method::kAdams}) {
    INFO(uavmpc::ode::ToString(method));
    ForcedDecaySystem system;
    CvodeIntegrator integrator(system, WithMethod(method));
    integrator.Reset(0.0, Vector::Constant(1, 1.0));
    const double times[] = {1e-3, 0.1, 0.1 + 0.2, 1.0 / 3.0, 0.7, 0.7 + 1e-13, 2.0, 6.283185307179586, 10.0};
    for (double t : times) {
      integrator.AdvanceTo(t);
      REQUIRE(integrator.time() == t);
      REQUIRE(std::abs(integrator.state()[0] - ForcedDecaySystem::Exact(1.0, t)) < 1e-8);
    }
    // Same time again: no work, no change.
    const long steps = integrator.stats().steps;
    integrator.AdvanceTo(10.0);
    CHECK(integrator.stats().steps == steps);
    CHECK(integrator.time() == 10.0);
  }
  SECTION("an interval below CVODE's starting resolution right after Reset") {
    ForcedDecaySystem system;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    integrator.Reset(1.0, Vector::Constant(1, 0.5));
    const double t_tiny = std::nextafter(1.0, 2.0);
    integrator.AdvanceTo(t_tiny);
    CHECK(integrator.time() == t_tiny);
    CHECK(std::abs(integrator.state()[0] - 0.5) < 1e-14);
    // Continue normally from there: x(t) for x(1) = 0.5 via the closed form shifted to t0 = 0.
    const double c = (0.5 - 0.5 * (std::sin(1.0) - std::cos(1.0))) * std::exp(1.0);  // x = c e^{−t} + …
    integrator.AdvanceTo(3.0);
    CHECK(std::abs(integrator.state()[0] - (c * std::exp(-3.0) + 0.5 * (std::sin(3.0) - std::cos(3.0)))) < 1e-8);
  }
}

TEST_CASE("ode: dense output by the interpolant leaves the step sequence to the stop unchanged", "[ode]") {
  for (Method method : {Method::kBdf, Method::kAdams}) {
    INFO(uavmpc::ode::ToString(method));
    ForcedDecaySystem plain_system;
    ForcedDecaySystem dense_system;
    CvodeIntegrator plain(plain_system, WithMethod(method));
    CvodeIntegrator dense(dense_system, WithMethod(method));
    plain.Reset(0.0, Vector::Constant(1, 2.0));
    dense.Reset(0.0, Vector::Constant(1, 2.0));
    for (int k = 1; k <= 20; ++k) {  // samples every 0.3, ten output points inside each
      const double t0 = 0.3 * (k - 1);
      const double t1 = 0.3 * k;
      for (int j = 1; j < 10; ++j) {
        const double tp = t0 + (t1 - t0) * j / 10.0;
        const double x = dense.Interpolate(tp, t1)[0];
        INFO("t = " << tp);
        REQUIRE(dense.time() == tp);
        // The interpolant's error is of the order of the local error control (rtol 1e-11).
        REQUIRE(std::abs(x - ForcedDecaySystem::Exact(2.0, tp)) <= 1e-8);
      }
      const double x_dense = dense.AdvanceTo(t1)[0];
      const double x_plain = plain.AdvanceTo(t1)[0];
      INFO("t = " << t1);
      // CVODE's step sizes do not depend on the output times: the same steps, the same numbers.
      REQUIRE(x_dense == x_plain);
      REQUIRE(dense.stats().steps == plain.stats().steps);
    }
    CHECK(dense.stats().reinitialisations == 0);
  }
  SECTION("a stop behind the steps already taken restarts at the current point") {
    ForcedDecaySystem system;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    integrator.Reset(0.0, Vector::Constant(1, 1.0));
    integrator.Interpolate(0.5, 2.0);  // CVODE has stepped past 0.5, maybe towards 2
    integrator.AdvanceTo(0.6);         // stop at 0.6, possibly behind CVODE's last step
    REQUIRE(integrator.time() == 0.6);
    REQUIRE(std::abs(integrator.state()[0] - ForcedDecaySystem::Exact(1.0, 0.6)) < 1e-8);
    integrator.AdvanceTo(3.0);
    REQUIRE(std::abs(integrator.state()[0] - ForcedDecaySystem::Exact(1.0, 3.0)) < 1e-8);
  }
  SECTION("t outside [time(), stop] is rejected") {
    ForcedDecaySystem system;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    integrator.Reset(1.0, Vector::Constant(1, 1.0));
    CHECK_THROWS_AS(integrator.Interpolate(2.5, 2.0), uavmpc::InvalidArgument);
    CHECK_THROWS_AS(integrator.Interpolate(0.5, 2.0), uavmpc::InvalidArgument);
  }
}

TEST_CASE("ode: failures throw with the CVODE flag name", "[ode]") {
  SECTION("too much work") {
    Matrix a(2, 2);
    a << 0.0, 1.0, -25.0, -0.1;
    LtiSystem system(a, Matrix::Zero(2, 1), false);
    IntegratorSettings settings;
    settings.max_steps = 5;
    CvodeIntegrator integrator(system, settings);
    integrator.Reset(0.0, Vector::Ones(2));
    try {
      integrator.AdvanceTo(100.0);
      FAIL("AdvanceTo should have thrown");
    } catch (const uavmpc::NumericalError& e) {
      const std::string message = e.what();
      INFO(message);
      CHECK(message.find("CV_TOO_MUCH_WORK") != std::string::npos);
      CHECK(message.find("CVode ") != std::string::npos);
      CHECK(message.find("at t = ") != std::string::npos);
      CHECK(message.find("mxstep") != std::string::npos);  // CVODE's own message, captured not printed
    }
    CHECK(integrator.time() > 0.0);
    CHECK(integrator.time() < 100.0);
    CHECK(integrator.stats().steps == 5);
    // After CV_TOO_MUCH_WORK the integration can be continued (5 steps per call here), and turned around.
    auto advance_in_pieces = [&integrator](double target) {
      int calls = 0;
      for (;;) {
        try {
          return integrator.AdvanceTo(target);
        } catch (const uavmpc::NumericalError&) {
          REQUIRE(++calls < 2000);
        }
      }
    };
    CHECK(Close(advance_in_pieces(0.5), linalg::Expm(a * 0.5) * Vector::Ones(2), 1e-8));
    CHECK(integrator.time() == 0.5);
    CHECK(Close(advance_in_pieces(0.0), Vector::Ones(2), 1e-8));
    CHECK(integrator.time() == 0.0);
    CHECK(integrator.stats().reinitialisations == 1);
  }
  SECTION("a non-finite derivative") {
    FaultySystem system;
    system.fault = FaultySystem::Fault::kNan;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    integrator.Reset(0.0, Vector::Ones(2));
    try {
      integrator.AdvanceTo(2.0);
      FAIL("AdvanceTo should have thrown");
    } catch (const uavmpc::NumericalError& e) {
      const std::string message = e.what();
      INFO(message);
      CHECK(message.find("CV_") != std::string::npos);
    }
    CHECK(integrator.time() <= 0.5 + 1e-12);
  }
  SECTION("an exception thrown by the system propagates unchanged; the integrator stays usable") {
    FaultySystem system;
    system.fault = FaultySystem::Fault::kThrow;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    integrator.Reset(0.0, Vector::Ones(2));
    CHECK_THROWS_AS(integrator.AdvanceTo(2.0), std::domain_error);
    system.fault = FaultySystem::Fault::kNone;
    integrator.Reset(0.0, Vector::Ones(2));
    const Vector x = integrator.AdvanceTo(2.0);
    CHECK(std::abs(x[0] - std::exp(-2.0)) < 1e-8);
    CHECK(std::abs(x[1] - std::exp(-4.0)) < 1e-8);
  }
  SECTION("bad settings") {
    ForcedDecaySystem system;
    auto message_of = [&system](const IntegratorSettings& settings) -> std::string {
      try {
        CvodeIntegrator integrator(system, settings);
      } catch (const uavmpc::InvalidArgument& e) {
        return e.what();
      }
      return "";
    };
    IntegratorSettings s;
    CHECK_NOTHROW(uavmpc::ode::Validate(s));
    s.relative_tolerance = 0.0;
    CHECK(message_of(s).find("relative_tolerance must be > 0") != std::string::npos);
    s.relative_tolerance = std::numeric_limits<double>::quiet_NaN();
    CHECK(message_of(s).find("relative_tolerance must be > 0") != std::string::npos);
    s = IntegratorSettings{};
    s.absolute_tolerance = -1e-12;
    CHECK(message_of(s).find("absolute_tolerance must be > 0") != std::string::npos);
    s = IntegratorSettings{};
    s.max_steps = 0;
    CHECK(message_of(s).find("max_steps must be > 0") != std::string::npos);
    s = IntegratorSettings{};
    s.max_step_size = -0.1;
    CHECK(message_of(s).find("max_step_size must be >= 0") != std::string::npos);
    s = IntegratorSettings{};
    s.method = static_cast<Method>(7);
    CHECK(message_of(s).find("method must be") != std::string::npos);
    // Every problem is reported at once.
    s = IntegratorSettings{};
    s.relative_tolerance = -1.0;
    s.max_steps = -3;
    const std::string both = message_of(s);
    CHECK(both.find("relative_tolerance must be > 0") != std::string::npos);
    CHECK(both.find("max_steps must be > 0") != std::string::npos);
    CHECK_THROWS_AS(uavmpc::ode::Validate(s), uavmpc::InvalidArgument);
  }
  SECTION("bad arguments") {
    ForcedDecaySystem system;
    CvodeIntegrator integrator(system, IntegratorSettings{});
    CHECK_FALSE(integrator.initialised());
    CHECK_THROWS_AS(integrator.AdvanceTo(1.0), uavmpc::InvalidArgument);
    CHECK_THROWS_AS(integrator.Reset(0.0, Vector::Zero(2)), uavmpc::InvalidArgument);
    CHECK_THROWS_AS(integrator.Reset(std::numeric_limits<double>::infinity(), Vector::Zero(1)),
                    uavmpc::InvalidArgument);
    integrator.Reset(0.0, Vector::Zero(1));
    CHECK(integrator.initialised());
    CHECK_THROWS_AS(integrator.AdvanceTo(std::numeric_limits<double>::quiet_NaN()), uavmpc::InvalidArgument);
  }
}

TEST_CASE("ode: statistics accumulate across re-initialisations", "[ode]") {
  for (Method method : {Method::kBdf, Method::kAdams}) {
    for (bool analytic_jacobian : {false, true}) {
      INFO(uavmpc::ode::ToString(method) << (analytic_jacobian ? ", analytic" : ", DQ") << " Jacobian");
      Matrix a(2, 2);
      a << 0.0, 1.0, -4.0, -0.4;
      LtiSystem system(a, Matrix::Identity(2, 2), analytic_jacobian);
      system.set_input(Vector::Ones(2));
      CvodeIntegrator integrator(system, WithMethod(method));
      CHECK(integrator.stats().steps == 0);
      auto run = [&] {
        integrator.Reset(0.0, Vector::Ones(2));
        integrator.AdvanceTo(1.0);
        integrator.AdvanceTo(3.0);
      };
      run();
      const uavmpc::ode::IntegratorStats once = integrator.stats();
      CHECK(once.steps > 0);
      CHECK(once.rhs_evaluations == system.derivative_calls);  // every call of Derivative is counted
      CHECK(once.nonlinear_iterations > 0);
      CHECK(once.last_step_size > 0.0);
      CHECK(once.reinitialisations == 0);
      if (method == Method::kBdf) {
        CHECK(once.jacobian_evaluations > 0);
        CHECK(once.linear_solver_setups > 0);
      } else {
        CHECK(once.jacobian_evaluations == 0);
        CHECK(once.linear_solver_setups == 0);
      }
      // An identical second run after Reset does exactly the same work again.
      run();
      const uavmpc::ode::IntegratorStats twice = integrator.stats();
      CHECK(twice.reinitialisations == 1);
      CHECK(twice.steps == 2 * once.steps);
      CHECK(twice.rhs_evaluations == 2 * once.rhs_evaluations);
      CHECK(twice.rhs_evaluations == system.derivative_calls);
      CHECK(twice.jacobian_evaluations == 2 * once.jacobian_evaluations);
      CHECK(twice.linear_solver_setups == 2 * once.linear_solver_setups);
      CHECK(twice.nonlinear_iterations == 2 * once.nonlinear_iterations);
      CHECK(twice.nonlinear_convergence_failures == 2 * once.nonlinear_convergence_failures);
      CHECK(twice.error_test_failures == 2 * once.error_test_failures);
      CHECK(twice.last_step_size == once.last_step_size);
      if (analytic_jacobian && method == Method::kBdf) {
        CHECK(system.jacobian_calls == twice.jacobian_evaluations);
      }
    }
  }
}

TEST_CASE("ode: settings are kept, max_step_size limits the step", "[ode]") {
  ForcedDecaySystem system;
  IntegratorSettings settings;
  settings.method = Method::kAdams;
  settings.relative_tolerance = 1e-6;
  settings.absolute_tolerance = 1e-8;
  settings.max_step_size = 0.01;
  CvodeIntegrator integrator(system, settings);
  CHECK(integrator.settings().method == Method::kAdams);
  CHECK(integrator.settings().max_step_size == 0.01);
  CHECK(integrator.dimension() == 1);
  integrator.Reset(0.0, Vector::Constant(1, 1.0));
  integrator.AdvanceTo(1.0);
  CHECK(integrator.stats().steps >= 100);
  CHECK(std::abs(integrator.stats().last_step_size) <= 0.01 + 1e-15);
  CHECK(std::abs(integrator.state()[0] - ForcedDecaySystem::Exact(1.0, 1.0)) < 1e-5);
}

TEST_CASE("ode: a zero-dimensional system only advances the time", "[ode]") {
  for (Method method : {Method::kBdf, Method::kAdams}) {
    StaticSystem system;
    CvodeIntegrator integrator(system, WithMethod(method));
    CHECK(integrator.dimension() == 0);
    integrator.Reset(0.0, Vector());
    CHECK(integrator.AdvanceTo(1.5).size() == 0);
    CHECK(integrator.time() == 1.5);
    integrator.AdvanceTo(-2.0);
    CHECK(integrator.time() == -2.0);
    integrator.Reset(3.0, Vector());
    CHECK(integrator.time() == 3.0);
    CHECK(integrator.stats().reinitialisations == 1);
    CHECK(integrator.stats().steps == 0);
    CHECK(integrator.stats().rhs_evaluations == 0);
    CHECK(system.calls == 0);
    CHECK_THROWS_AS(integrator.Reset(0.0, Vector::Zero(1)), uavmpc::InvalidArgument);
  }
}

TEST_CASE("ode: the integrator can be moved mid-integration", "[ode]") {
  ForcedDecaySystem system;
  CvodeIntegrator first(system, IntegratorSettings{});
  first.Reset(0.0, Vector::Constant(1, 2.0));
  first.AdvanceTo(1.0);
  CvodeIntegrator second(std::move(first));
  CHECK(second.time() == 1.0);
  second.AdvanceTo(2.0);
  CHECK(std::abs(second.state()[0] - ForcedDecaySystem::Exact(2.0, 2.0)) < 1e-8);
  ForcedDecaySystem other_system;
  CvodeIntegrator third(other_system, WithMethod(Method::kAdams));
  third = std::move(second);
  third.AdvanceTo(4.0);
  CHECK(third.time() == 4.0);
  CHECK(std::abs(third.state()[0] - ForcedDecaySystem::Exact(2.0, 4.0)) < 1e-8);
  CHECK(third.settings().method == Method::kBdf);
}
