/// CVODE wrapper (SUNDIALS 6.x): see cvode_integrator.hpp.
///
/// Design notes
///  * One SUNContext per integrator (SUNDIALS 6 requires a context for every object; it must be
///    freed last). All SUNDIALS objects live in Impl, which is heap-allocated and never moves, so
///    the user-data pointer handed to CVODE stays valid when the integrator is moved.
///  * CVODE's counters restart at every CVodeReInit (the linear/nonlinear solver counters at the
///    first CVode call after it). The counters read after each CVode call are therefore the counts
///    "since the last (re)initialisation"; they are folded into a running base before each
///    re-initialisation.
///  * C++ exceptions must not unwind through CVODE's C frames: callbacks catch everything, store
///    the exception and return an unrecoverable error; AdvanceTo rethrows it.
///  * SUNDIALS 6.4 has no CVodeClearStopTime and keeps the stop time set once reached, so the stop
///    time is (re)set before every CVode call.
#include "ode/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include "core/error.hpp"

namespace uavmpc::ode {

namespace {

static_assert(std::is_same<realtype, double>::value, "uavmpc requires SUNDIALS in double precision");

std::string FormatDouble(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

/// CVodeGetReturnFlagName / CVodeGetLinReturnFlagName return a malloc'ed string the caller frees.
std::string FlagName(long flag, bool linear_solver_interface) {
  char* name = linear_solver_interface ? CVodeGetLinReturnFlagName(flag) : CVodeGetReturnFlagName(flag);
  if (name == nullptr) {
    return "flag " + std::to_string(flag);
  }
  std::string result(name);
  std::free(name);
  return result;
}

bool AllFinite(const double* values, long count) {
  for (long i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) {
      return false;
    }
  }
  return true;
}

}  // namespace

const char* ToString(Method m) {
  switch (m) {
    case Method::kBdf:
      return "bdf";
    case Method::kAdams:
      return "adams";
    case Method::kZoh:
      return "zoh";
    case Method::kAuto:
      return "auto";
  }
  return "unknown";
}

void Validate(const IntegratorSettings& settings) {
  std::string problems;
  auto add = [&problems](const std::string& sentence) {
    if (!problems.empty()) {
      problems += ' ';
    }
    problems += sentence;
  };
  if (settings.method != Method::kBdf && settings.method != Method::kAdams && settings.method != Method::kZoh &&
      settings.method != Method::kAuto) {
    add("method must be bdf, adams, zoh or auto.");
  }
  if (!(std::isfinite(settings.relative_tolerance) && settings.relative_tolerance > 0.0)) {
    add("relative_tolerance must be > 0 and finite, got " + FormatDouble(settings.relative_tolerance) + ".");
  } else if (!(settings.relative_tolerance < 1.0)) {
    add("relative_tolerance must be < 1, got " + FormatDouble(settings.relative_tolerance) + ".");
  }
  if (!(std::isfinite(settings.absolute_tolerance) && settings.absolute_tolerance > 0.0)) {
    add("absolute_tolerance must be > 0 and finite, got " + FormatDouble(settings.absolute_tolerance) + ".");
  }
  if (settings.max_steps <= 0) {
    add("max_steps must be > 0, got " + std::to_string(settings.max_steps) + ".");
  }
  if (!(std::isfinite(settings.max_step_size) && settings.max_step_size >= 0.0)) {
    add("max_step_size must be >= 0 and finite (0: no limit), got " + FormatDouble(settings.max_step_size) + ".");
  }
  if (!problems.empty()) {
    throw InvalidArgument("invalid integrator settings: " + problems);
  }
}

struct CvodeIntegrator::Impl {
  /// Counts since the last (re)initialisation, as CVODE reports them.
  struct RawCounters {
    long steps = 0, rhs = 0, rhs_ls = 0, jac = 0, setups = 0, nni = 0, ncfn = 0, netf = 0;
    double last_step = 0.0;
  };

  Impl(OdeSystem& sys, const IntegratorSettings& s) : system(&sys), settings(s), n(sys.dimension()) {}

  ~Impl() {
    // CVODE first (it refers to the solvers), the context last.
    if (cvode != nullptr) {
      CVodeFree(&cvode);
    }
    if (nonlinear_solver != nullptr) {
      SUNNonlinSolFree(nonlinear_solver);
    }
    if (linear_solver != nullptr) {
      SUNLinSolFree(linear_solver);
    }
    if (matrix != nullptr) {
      SUNMatDestroy(matrix);
    }
    if (y != nullptr) {
      N_VDestroy(y);
    }
    if (context != nullptr) {
      SUNContext_Free(&context);
    }
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // ---- CVODE callbacks (no exception may escape) ----

  static int Rhs(realtype t, N_Vector y_vec, N_Vector ydot_vec, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    double* ydot = N_VGetArrayPointer_Serial(ydot_vec);
    try {
      self->system->Derivative(t, N_VGetArrayPointer_Serial(y_vec), ydot);
    } catch (...) {
      self->pending_exception = std::current_exception();
      return -1;  // unrecoverable: CVODE stops with CV_RHSFUNC_FAIL
    }
    return AllFinite(ydot, self->n) ? 0 : 1;  // recoverable: CVODE retries with a smaller step
  }

  static int Jac(realtype t, N_Vector y_vec, N_Vector /*fy*/, SUNMatrix jac, void* user_data, N_Vector /*tmp1*/,
                 N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(user_data);
    double* data = SUNDenseMatrix_Data(jac);  // column-major, leading dimension n
    try {
      self->system->Jacobian(t, N_VGetArrayPointer_Serial(y_vec), data);
    } catch (...) {
      self->pending_exception = std::current_exception();
      return -1;
    }
    return AllFinite(data, static_cast<long>(self->n) * self->n) ? 0 : 1;
  }

  static void ErrorHandler(int /*error_code*/, const char* module, const char* function, char* message,
                           void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    try {
      self->last_message.clear();
      self->last_message.append(module != nullptr ? module : "?")
          .append("/")
          .append(function != nullptr ? function : "?")
          .append(": ")
          .append(message != nullptr ? message : "");
    } catch (...) {  // out of memory while recording a message: drop it
    }
  }

  // ---- helpers ----

  [[noreturn]] void Fail(const char* function, int flag, bool linear_solver_interface, const std::string& what) {
    std::string text = std::string("CvodeIntegrator: ") + function + " failed with " +
                       FlagName(flag, linear_solver_interface) + " (" + std::to_string(flag) + ") " + what;
    if (!last_message.empty()) {
      text += " [" + last_message + "]";
    }
    throw NumericalError(text);
  }

  void Check(int flag, const char* function, bool linear_solver_interface = false) {
    if (flag < 0) {
      Fail(function, flag, linear_solver_interface, "at t = " + FormatDouble(time));
    }
  }

  void Allocate() {
    UAVMPC_DEMAND(n >= 0, "system dimension must be >= 0, got " + std::to_string(n));
    state = Vector::Zero(n);
    scratch = Vector::Zero(n);
    if (n == 0) {
      return;  // static system: no CVODE at all
    }
    if (SUNContext_Create(nullptr, &context) != 0 || context == nullptr) {
      throw NumericalError("CvodeIntegrator: SUNContext_Create failed");
    }
    y = N_VNew_Serial(static_cast<sunindextype>(n), context);
    if (y == nullptr) {
      throw NumericalError("CvodeIntegrator: N_VNew_Serial failed");
    }
    N_VConst(0.0, y);
    cvode = CVodeCreate(settings.method == Method::kBdf ? CV_BDF : CV_ADAMS, context);
    if (cvode == nullptr) {
      throw NumericalError("CvodeIntegrator: CVodeCreate failed");
    }
    Check(CVodeSetErrHandlerFn(cvode, &Impl::ErrorHandler, this), "CVodeSetErrHandlerFn");
    Check(CVodeSetUserData(cvode, this), "CVodeSetUserData");
    if (settings.method == Method::kBdf) {
      matrix = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), context);
      if (matrix == nullptr) {
        throw NumericalError("CvodeIntegrator: SUNDenseMatrix failed");
      }
      linear_solver = SUNLinSol_Dense(y, matrix, context);
      if (linear_solver == nullptr) {
        throw NumericalError("CvodeIntegrator: SUNLinSol_Dense failed");
      }
    } else {
      nonlinear_solver = SUNNonlinSol_FixedPoint(y, 0, context);
      if (nonlinear_solver == nullptr) {
        throw NumericalError("CvodeIntegrator: SUNNonlinSol_FixedPoint failed");
      }
    }
  }

  /// CVodeInit and everything that must follow it (tolerances, solvers need the CVODE vectors).
  void InitialiseCvode(double t0) {
    Check(CVodeInit(cvode, &Impl::Rhs, t0, y), "CVodeInit");
    Check(CVodeSStolerances(cvode, settings.relative_tolerance, settings.absolute_tolerance), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(cvode, settings.max_steps), "CVodeSetMaxNumSteps");
    if (settings.max_step_size > 0.0) {
      Check(CVodeSetMaxStep(cvode, settings.max_step_size), "CVodeSetMaxStep");
    }
    if (settings.method == Method::kBdf) {
      Check(CVodeSetLinearSolver(cvode, linear_solver, matrix), "CVodeSetLinearSolver", true);
      if (system->has_jacobian()) {
        Check(CVodeSetJacFn(cvode, &Impl::Jac), "CVodeSetJacFn", true);
      }
    } else {
      Check(CVodeSetNonlinearSolver(cvode, nonlinear_solver), "CVodeSetNonlinearSolver");
    }
    cvode_initialised = true;
  }

  /// Restarts CVODE at (time, state) (y must already hold state).
  void ReinitialiseCvode(double t0) {
    FoldCounters();
    ++reinitialisations;
    Check(CVodeReInit(cvode, t0, y), "CVodeReInit");
    direction = 0;
    UpdateStats();
  }

  void FoldCounters() {
    base.steps += raw.steps;
    base.rhs += raw.rhs + raw.rhs_ls;
    base.jac += raw.jac;
    base.setups += raw.setups;
    base.nni += raw.nni;
    base.ncfn += raw.ncfn;
    base.netf += raw.netf;
    if (raw.steps > 0) {
      base.last_step = raw.last_step;
    }
    raw = RawCounters{};
  }

  void ReadCounters() {
    // These only fail for a null memory block, which cannot happen here.
    (void)CVodeGetNumSteps(cvode, &raw.steps);
    (void)CVodeGetNumRhsEvals(cvode, &raw.rhs);
    (void)CVodeGetNumLinSolvSetups(cvode, &raw.setups);
    (void)CVodeGetNumErrTestFails(cvode, &raw.netf);
    (void)CVodeGetNonlinSolvStats(cvode, &raw.nni, &raw.ncfn);
    (void)CVodeGetLastStep(cvode, &raw.last_step);
    if (settings.method == Method::kBdf) {
      (void)CVodeGetNumJacEvals(cvode, &raw.jac);
      (void)CVodeGetNumLinRhsEvals(cvode, &raw.rhs_ls);
    }
  }

  void UpdateStats() {
    stats.steps = base.steps + raw.steps;
    stats.rhs_evaluations = base.rhs + raw.rhs + raw.rhs_ls;
    stats.jacobian_evaluations = base.jac + raw.jac;
    stats.linear_solver_setups = base.setups + raw.setups;
    stats.nonlinear_iterations = base.nni + raw.nni;
    stats.nonlinear_convergence_failures = base.ncfn + raw.ncfn;
    stats.error_test_failures = base.netf + raw.netf;
    stats.reinitialisations = reinitialisations;
    stats.last_step_size = raw.steps > 0 ? raw.last_step : base.last_step;
  }

  void Reset(double t0, const Eigen::Ref<const Vector>& x0) {
    UAVMPC_DEMAND(std::isfinite(t0), "t0 must be finite, got " + FormatDouble(t0));
    UAVMPC_DEMAND(x0.size() == n,
                  "x0 has size " + std::to_string(x0.size()) + ", the system dimension is " + std::to_string(n));
    UAVMPC_DEMAND(x0.allFinite(), "x0 must be finite");
    pending_exception = nullptr;
    last_message.clear();
    if (n == 0) {
      if (initialised) {
        ++reinitialisations;
        stats.reinitialisations = reinitialisations;
      }
      time = t0;
      initialised = true;
      return;
    }
    double* data = N_VGetArrayPointer_Serial(y);
    for (Index i = 0; i < n; ++i) {
      data[i] = x0[i];
    }
    state = x0;
    time = t0;
    if (!cvode_initialised) {
      InitialiseCvode(t0);
    } else {
      ReinitialiseCvode(t0);
    }
    direction = 0;
    initialised = true;
  }

  /// Interval too short for CVODE to start (it rejects |t - t0| < 2 u max(|t|, |t0|)): one explicit
  /// Euler step, exact to rounding, then restart CVODE there.
  void TinyStep(double t) {
    system->Derivative(time, state.data(), scratch.data());
    base.rhs += 1;
    if (!scratch.allFinite()) {
      throw NumericalError("CvodeIntegrator: the derivative is not finite at t = " + FormatDouble(time));
    }
    state += (t - time) * scratch;
    double* data = N_VGetArrayPointer_Serial(y);
    for (Index i = 0; i < n; ++i) {
      data[i] = state[i];
    }
    time = t;
    ReinitialiseCvode(t);
  }

  const Vector& Interpolate(double t, double stop) {
    UAVMPC_DEMAND(initialised, "Reset must be called before Interpolate");
    UAVMPC_DEMAND(std::isfinite(stop), "stop must be finite, got " + FormatDouble(stop));
    UAVMPC_DEMAND(std::isfinite(t), "t must be finite, got " + FormatDouble(t));
    UAVMPC_DEMAND((stop - t) * (t - time) >= 0.0, "t = " + FormatDouble(t) + " must lie between time() = " +
                                                      FormatDouble(time) + " and stop = " + FormatDouble(stop));
    if (n == 0 || t == time) {
      time = t;
      return state;
    }
    if (t == stop || TinyFirstInterval(stop)) {
      return AdvanceTo(t);
    }
    Prepare(stop, t > time ? 1 : -1);
    // CV_ONE_STEP towards stop until CVODE has passed t, then its interpolant at t (CVodeGetDky).
    // One-step mode with tout = stop makes the steps (CVODE's initial step estimate included)
    // exactly those AdvanceTo(stop) would take: output points do not perturb the trajectory.
    const double t_start = time;
    const int new_direction = t > time ? 1 : -1;
    realtype t_reached = time;
    if (direction != 0) {
      (void)CVodeGetCurrentTime(cvode, &t_reached);
    }
    long calls = 0;
    while ((t - t_reached) * new_direction > 0.0) {
      if (++calls > settings.max_steps) {
        time = t_reached;
        Fail("CVode", CV_TOO_MUCH_WORK, false,
             "at t = " + FormatDouble(t_reached) + " while interpolating at t = " + FormatDouble(t));
      }
      CallCvode(stop, stop, CV_ONE_STEP, new_direction, t_start, &t_reached);
    }
    Check(CVodeGetDky(cvode, t, 0, y), "CVodeGetDky");
    const double* data = N_VGetArrayPointer_Serial(y);
    for (Index i = 0; i < n; ++i) {
      state[i] = data[i];
    }
    time = t;
    return state;
  }

  /// CVODE rejects |t − t0| < 2 u max(|t|, |t0|) right after (re)initialisation.
  bool TinyFirstInterval(double t) const {
    const double eps = std::numeric_limits<double>::epsilon();
    return raw.steps == 0 && std::abs(t - time) <= 4.0 * eps * std::max(std::abs(t), std::abs(time));
  }

  /// Before integrating from time towards tstop: CVODE cannot turn around, nor stop behind its last
  /// step (after an Interpolate towards a later stop); then restart at the current point (y may hold
  /// a stale value).
  void Prepare(double tstop, int new_direction) {
    realtype t_internal = time;  // where CVODE's own steps have reached (ahead of time after Interpolate)
    if (direction != 0) {
      (void)CVodeGetCurrentTime(cvode, &t_internal);
    }
    if (direction != 0 && (new_direction != direction || (tstop - t_internal) * direction < 0.0)) {
      double* data = N_VGetArrayPointer_Serial(y);
      for (Index i = 0; i < n; ++i) {
        data[i] = state[i];
      }
      ReinitialiseCvode(time);
    }
  }

  /// One CVode call (mode CV_NORMAL or CV_ONE_STEP) with the stop time tstop; copies y into state,
  /// updates the statistics and turns failures into exceptions (time = the point reached).
  void CallCvode(double tout, double tstop, int mode, int new_direction, double t_start, realtype* t_reached) {
    pending_exception = nullptr;
    last_message.clear();
    Check(CVodeSetStopTime(cvode, tstop), "CVodeSetStopTime");
    const int flag = CVode(cvode, tout, y, t_reached, mode);
    ReadCounters();
    UpdateStats();
    const double* data = N_VGetArrayPointer_Serial(y);
    for (Index i = 0; i < n; ++i) {
      state[i] = data[i];
    }
    if (raw.steps > 0) {
      direction = new_direction;  // CVODE has stepped this way, even if it then failed
    }
    if (pending_exception) {
      time = *t_reached;
      std::exception_ptr e = std::exchange(pending_exception, nullptr);
      std::rethrow_exception(e);
    }
    if (flag < 0) {
      time = *t_reached;
      Fail("CVode", flag, false,
           "at t = " + FormatDouble(*t_reached) + " while integrating from t = " + FormatDouble(t_start) +
               " to t = " + FormatDouble(tout));
    }
  }

  /// CVode in CV_NORMAL mode to t with the stop time t: the last step ends exactly there.
  const Vector& AdvanceTo(double t) {
    UAVMPC_DEMAND(initialised, "Reset must be called before AdvanceTo");
    UAVMPC_DEMAND(std::isfinite(t), "t must be finite, got " + FormatDouble(t));
    if (n == 0 || t == time) {
      time = t;
      return state;
    }
    const int new_direction = t > time ? 1 : -1;
    Prepare(t, new_direction);
    if (TinyFirstInterval(t)) {
      TinyStep(t);
      return state;
    }
    const double t_start = time;
    realtype t_reached = time;
    CallCvode(t, t, CV_NORMAL, new_direction, t_start, &t_reached);
    time = t;  // CVODE returns t_reached == t (stop time); keep it bit-exact regardless
    return state;
  }

  OdeSystem* system;
  IntegratorSettings settings;
  int n;

  SUNContext context = nullptr;
  void* cvode = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;

  bool initialised = false;
  bool cvode_initialised = false;
  int direction = 0;  // of the integration since the last (re)initialisation; 0: none yet
  double time = 0.0;
  Vector state;
  Vector scratch;

  RawCounters raw;
  RawCounters base;  // rhs holds rhs + rhs_ls
  long reinitialisations = 0;
  IntegratorStats stats;

  std::string last_message;
  std::exception_ptr pending_exception;
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, const IntegratorSettings& settings) {
  Validate(settings);
  if (settings.method == Method::kZoh || settings.method == Method::kAuto)
    throw InvalidArgument(std::string("CvodeIntegrator: method ") + ToString(settings.method) +
                          " is the simulator's choice, not a CVODE method");
  impl_ = std::make_unique<Impl>(system, settings);
  impl_->Allocate();
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

void CvodeIntegrator::Reset(double t0, const Eigen::Ref<const Vector>& x0) { impl_->Reset(t0, x0); }
const Vector& CvodeIntegrator::AdvanceTo(double t) { return impl_->AdvanceTo(t); }
const Vector& CvodeIntegrator::Interpolate(double t, double stop) { return impl_->Interpolate(t, stop); }
double CvodeIntegrator::time() const { return impl_->time; }
const Vector& CvodeIntegrator::state() const { return impl_->state; }
const IntegratorStats& CvodeIntegrator::stats() const { return impl_->stats; }
const IntegratorSettings& CvodeIntegrator::settings() const { return impl_->settings; }
int CvodeIntegrator::dimension() const { return impl_->n; }
bool CvodeIntegrator::initialised() const { return impl_->initialised; }

}  // namespace uavmpc::ode
