#pragma once
/// CVODE (SUNDIALS 6) wrapper: integrates ẋ = f(t, x), x ∈ R^n, from a (re)initialisation point to
/// exactly a requested time, in either direction of time.
///
/// This is the only part of uavmpc that includes SUNDIALS; no SUNDIALS type appears here (pimpl).
///
/// Typical use (zero-order-hold plant between controller samples):
///   plant.set_input(u_k);
///   integrator.Reset(t_k, x_k);             // the input jumped: restart the multistep history
///   x_k1 = integrator.AdvanceTo(t_k1);      // CVODE never steps past t_k1 (stop time)
/// and, for a matrix Riccati ODE integrated backwards, Reset(T, vec(P_T)) then AdvanceTo(t) with t < T.
///
/// Errors: bad settings or arguments throw uavmpc::InvalidArgument; integrator failures throw
/// uavmpc::NumericalError with the CVODE function, its return flag name (e.g. CV_TOO_MUCH_WORK),
/// the time reached and CVODE's own message. Nothing is printed.
#include <memory>

#include "core/types.hpp"  // uavmpc::Matrix, Vector (Eigen dynamic), Index

namespace uavmpc::ode {

/// Linear multistep family. kBdf: variable-order BDF (orders 1–5) with Newton iteration and a dense
/// direct linear solver (analytic Jacobian if the system provides one, else difference quotients);
/// for stiff problems. kAdams: Adams–Moulton (orders 1–12) with fixed-point iteration, no Jacobian;
/// for non-stiff problems. kZoh and kAuto are not CVODE methods: kZoh names the simulator's own
/// zero-order-hold propagation of plants that provide one (sim::StepPropagator, docs/simulator.md),
/// kAuto lets the simulator choose (zoh where that propagation is exact, bdf otherwise); the
/// settings carry them so that a scenario chooses where it chooses bdf or adams, and
/// CvodeIntegrator rejects both.
enum class Method { kBdf, kAdams, kZoh, kAuto };

/// "bdf", "adams", "zoh" or "auto" ("unknown" for a value outside the enumeration).
const char* ToString(Method m);

struct IntegratorSettings {
  Method method = Method::kBdf;
  double relative_tolerance = 1e-11;  ///< scalar relative tolerance, in (0, 1)
  double absolute_tolerance = 1e-13;  ///< scalar absolute tolerance (all components), > 0
  long max_steps = 100000;            ///< per AdvanceTo call (CVodeSetMaxNumSteps), > 0
  double max_step_size = 0.0;         ///< |h| limit (CVodeSetMaxStep); 0: no limit
};

/// Validates settings; throws InvalidArgument listing every problem, one sentence each
/// ("relative_tolerance must be > 0 and finite, got -1.").
void Validate(const IntegratorSettings& settings);

/// Counters accumulated over the whole life of the integrator, across re-initialisations (CVODE
/// itself resets its counters at every CVodeReInit; this wrapper adds them up).
struct IntegratorStats {
  long steps = 0;                           ///< internal steps taken (CVodeGetNumSteps)
  long rhs_evaluations = 0;                 ///< calls of OdeSystem::Derivative, including those made
                                            ///< for difference-quotient Jacobians
                                            ///< (CVodeGetNumRhsEvals + CVodeGetNumLinRhsEvals)
  long jacobian_evaluations = 0;            ///< Jacobian evaluations, analytic or DQ (BDF only)
  long linear_solver_setups = 0;            ///< CVodeGetNumLinSolvSetups (0 for Adams)
  long nonlinear_iterations = 0;            ///< Newton or fixed-point iterations
  long nonlinear_convergence_failures = 0;  ///< CVodeGetNumNonlinSolvConvFails
  long error_test_failures = 0;             ///< CVodeGetNumErrTestFails
  long reinitialisations = 0;               ///< CVodeReInit calls: every Reset after the first, direction
                                            ///< reversals, restarts after a sub-roundoff interval
  double last_step_size = 0.0;              ///< signed: negative when integrating backwards
  long exponentials = 0;                    ///< method zoh (the simulator's propagator): matrix
                                            ///< exponentials evaluated; CVODE: 0
};

/// ẋ = f(t, x), x ∈ R^n. Implemented by the plant (and later the Riccati ODE).
/// Callbacks may throw: the exception is caught before it reaches CVODE and rethrown unchanged from
/// AdvanceTo. A non-finite derivative is reported to CVODE as a recoverable error (it retries with a
/// smaller step, and AdvanceTo throws NumericalError if that keeps failing).
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  /// n ≥ 0; must stay constant over the life of an integrator using this system.
  virtual int dimension() const = 0;
  /// xdot[0..n) = f(t, x[0..n)). x and xdot do not alias.
  virtual void Derivative(double t, const double* x, double* xdot) = 0;
  /// Optional analytic Jacobian ∂f/∂x (n×n, column-major into jacobian[0..n*n), entry (i, j) at
  /// jacobian[i + j*n]; the buffer arrives zeroed). Default: not provided → CVODE's difference
  /// quotient. Used with Method::kBdf only.
  virtual bool has_jacobian() const { return false; }
  virtual void Jacobian(double t, const double* x, double* jacobian) {
    (void)t;
    (void)x;
    (void)jacobian;
  }
};

class CvodeIntegrator {
 public:
  /// Validates settings (InvalidArgument, also for Method::kZoh and kAuto) and allocates all CVODE memory for
  /// system.dimension() states. The system must outlive the integrator.
  CvodeIntegrator(OdeSystem& system, const IntegratorSettings& settings);
  ~CvodeIntegrator();
  /// A moved-from integrator may only be destroyed or assigned to.
  CvodeIntegrator(CvodeIntegrator&&) noexcept;
  CvodeIntegrator& operator=(CvodeIntegrator&&) noexcept;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// (Re)start at (t0, x0), x0 of size n, t0 finite: the first call initialises CVODE (CVodeInit),
  /// later calls re-initialise it (CVodeReInit; counted in stats().reinitialisations), discarding
  /// the step history — call it whenever the right-hand side jumps (new held input).
  void Reset(double t0, const Eigen::Ref<const Vector>& x0);

  /// Integrates from time() to exactly t (CVODE stop time = t; f is never evaluated beyond t),
  /// forwards or backwards. Afterwards time() == t bit for bit. Returns state() (size n).
  /// t == time() returns immediately. Reversing the direction of integration relative to the
  /// previous call re-initialises at the current point (counted as a re-initialisation). An
  /// interval right after (re)initialisation too short for CVODE to start (|t − t0| of a few ulps)
  /// is taken as one explicit Euler step. After a NumericalError the integration may be continued
  /// (e.g. after CV_TOO_MUCH_WORK) or restarted with Reset.
  /// For n = 0 no integration takes place: only the time is set.
  /// Throws InvalidArgument before Reset or for a non-finite t, NumericalError on failure (then
  /// time() and state() hold the point CVODE reached).
  const Vector& AdvanceTo(double t);

  /// Dense output: the state at t, where t lies between time() and stop (same direction), by
  /// CVODE's interpolant (CVode in CV_NORMAL mode with the stop time `stop`; Hindmarsh et al.,
  /// CVODE guide §2.1 / CVodeGetDky). CVODE steps until it passes t but never beyond stop, so a
  /// following AdvanceTo(stop) continues the same step sequence instead of restarting at t. Use it
  /// for output points inside an interval on which the right-hand side is smooth; the error is that
  /// of the method's own interpolating polynomial (same order as the local error control).
  /// Afterwards time() == t and state() is the interpolated state. Errors as AdvanceTo.
  const Vector& Interpolate(double t, double stop);

  double time() const;
  const Vector& state() const;
  const IntegratorStats& stats() const;
  const IntegratorSettings& settings() const;
  /// n, as reported by the system at construction.
  int dimension() const;
  /// True once Reset has been called.
  bool initialised() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace uavmpc::ode
