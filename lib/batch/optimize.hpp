#pragma once
/// Bound-constrained derivative-free minimisation with optional inequality constraints, on NLopt's
/// C API (libnlopt; S. G. Johnson, The NLopt nonlinear-optimization package,
/// https://github.com/stevengj/nlopt). The algorithms offered (all local, derivative-free):
///  * cobyla      NLOPT_LN_COBYLA: Constrained Optimization BY Linear Approximations, M. J. D. Powell,
///                "A direct search optimization method that models the objective and constraint
///                functions by linear interpolation", in Advances in Optimization and Numerical
///                Analysis, Kluwer 1994, pp. 51-67. The only one here that takes constraints.
///  * bobyqa      NLOPT_LN_BOBYQA: Bound Optimization BY Quadratic Approximation, M. J. D. Powell,
///                "The BOBYQA algorithm for bound constrained optimization without derivatives",
///                Cambridge report NA2009/06. Bounds only.
///  * neldermead  NLOPT_LN_NELDERMEAD: J. A. Nelder and R. Mead, "A simplex method for function
///                minimization", The Computer Journal 7, 308-313 (1965), with NLopt's bound handling
///                (J. A. Richardson and J. L. Kuester, Comm. ACM 16, 487 (1973)). Bounds only.
///  * sbplx       NLOPT_LN_SBPLX: T. Rowan's Subplex (Nelder-Mead on subspaces), "Functional
///                Stability Analysis of Numerical Algorithms", Ph.D. thesis, U. Texas Austin, 1990,
///                re-implemented in NLopt. Bounds only.
/// Constraints with an algorithm that does not take them are an error (no augmented Lagrangian).
///
/// Failed points: an evaluation may report `ok = false` (a run that fails, an undefined metric).
/// NLopt then sees `penalty` as the objective and as every constraint value (finite: NLopt must not
/// see NaN); non-finite values of an ok evaluation are clamped to ±penalty. The point is recorded
/// in the history as infeasible with its error message.
///
/// The best point is chosen from the history, not taken from NLopt's answer: the evaluation with
/// the lowest objective among those that are ok and meet every constraint exactly (g_i ≤ 0; the
/// first one on ties); if there is none, the ok evaluation with the smallest total violation
/// Σ max(0, g_i); if no evaluation is ok, none. Deterministic: the same problem gives the same
/// sequence of evaluations (the algorithms here use no random numbers).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace uavmpc::batch {

enum class Algorithm { kCobyla, kBobyqa, kNelderMead, kSbplx };

/// "cobyla", "bobyqa", "neldermead", "sbplx" (case-insensitive). Throws UsageError listing them.
Algorithm ParseAlgorithm(const std::string& name);
std::string AlgorithmName(Algorithm a);       ///< the short name above
std::string AlgorithmNloptName(Algorithm a);  ///< e.g. "NLOPT_LN_COBYLA"
bool TakesConstraints(Algorithm a);

struct Evaluation {
  bool ok = true;  ///< false: the point failed (objective and constraints meaningless)
  double objective = 0.0;
  std::vector<double> constraints;  ///< g_i(x); met when ≤ 0
  std::string error;                ///< why it failed
};

struct OptimizeOptions {
  Algorithm algorithm = Algorithm::kCobyla;
  std::vector<double> lower, upper, start;  ///< the optimiser's variables
  std::size_t num_constraints = 0;
  int max_evals = 100;  ///< NLopt's maxeval (objective evaluations)
  double xtol = 1e-6;   ///< NLopt xtol_abs per variable = xtol · (upper − lower)
  double penalty = 1e10;
};

struct HistoryEntry {
  std::vector<double> x;
  Evaluation eval;
  bool feasible = false;  ///< ok and every g_i ≤ 0
};

struct OptimizeResult {
  int nlopt_code = 0;           ///< nlopt_result
  std::string nlopt_code_name;  ///< e.g. "NLOPT_XTOL_REACHED"
  std::vector<HistoryEntry> history;
  std::ptrdiff_t best = -1;  ///< index into history (see above), -1 if no evaluation was ok
  bool best_feasible = false;
};

/// Minimises f over the box. Throws UsageError for inconsistent options (sizes, lower ≥ upper, a
/// start outside the box, max_evals < 1, constraints with an algorithm without them); an exception
/// thrown by f stops NLopt and is rethrown.
OptimizeResult Optimize(const OptimizeOptions& options, const std::function<Evaluation(const std::vector<double>&)>& f);

/// The name of an nlopt_result code ("NLOPT_SUCCESS", "NLOPT_MAXEVAL_REACHED", …).
std::string NloptResultName(int code);

}  // namespace uavmpc::batch
