// NLopt C API wrapper (batch/optimize.hpp).
#include "batch/optimize.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <memory>

#include "batch/grid.hpp"

namespace uavmpc::batch {
namespace {

struct AlgorithmInfo {
  Algorithm algorithm;
  const char* name;
  const char* nlopt_name;
  nlopt_algorithm nlopt;
  bool constraints;
};
constexpr AlgorithmInfo kAlgorithms[] = {
    {Algorithm::kCobyla, "cobyla", "NLOPT_LN_COBYLA", NLOPT_LN_COBYLA, true},
    {Algorithm::kBobyqa, "bobyqa", "NLOPT_LN_BOBYQA", NLOPT_LN_BOBYQA, false},
    {Algorithm::kNelderMead, "neldermead", "NLOPT_LN_NELDERMEAD", NLOPT_LN_NELDERMEAD, false},
    {Algorithm::kSbplx, "sbplx", "NLOPT_LN_SBPLX", NLOPT_LN_SBPLX, false},
};
const AlgorithmInfo& Info(Algorithm a) {
  for (const auto& i : kAlgorithms)
    if (i.algorithm == a) return i;
  return kAlgorithms[0];
}

/// The state shared by the NLopt callbacks: the user's function, the history and the last
/// evaluation (NLopt's COBYLA calls the objective and then the constraints at the same x).
struct State {
  const std::function<Evaluation(const std::vector<double>&)>* f = nullptr;
  const OptimizeOptions* options = nullptr;
  std::vector<HistoryEntry> history;
  std::exception_ptr error;
  nlopt_opt opt = nullptr;

  const HistoryEntry* At(unsigned n, const double* x) {
    std::vector<double> xv(x, x + n);
    if (!history.empty() && history.back().x == xv) return &history.back();
    HistoryEntry h;
    h.x = xv;
    try {
      h.eval = (*f)(xv);
    } catch (...) {
      error = std::current_exception();
      nlopt_force_stop(opt);
      return nullptr;
    }
    if (h.eval.ok && h.eval.constraints.size() != options->num_constraints) {
      error = std::make_exception_ptr(
          std::logic_error("Optimize: the evaluation returned the wrong number of constraints"));
      nlopt_force_stop(opt);
      return nullptr;
    }
    h.feasible = h.eval.ok && !std::isnan(h.eval.objective) &&
                 std::all_of(h.eval.constraints.begin(), h.eval.constraints.end(), [](double g) { return g <= 0.0; });
    history.push_back(std::move(h));
    return &history.back();
  }
  double Clamp(double v) const {
    const double p = options->penalty;
    if (std::isnan(v)) return p;
    return std::clamp(v, -p, p);
  }
};

double Objective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* s = static_cast<State*>(data);
  const HistoryEntry* h = s->At(n, x);
  if (!h || !h->eval.ok) return s->options->penalty;
  return s->Clamp(h->eval.objective);
}

void Constraints(unsigned m, double* result, unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* s = static_cast<State*>(data);
  const HistoryEntry* h = s->At(n, x);
  for (unsigned i = 0; i < m; ++i)
    result[i] = (!h || !h->eval.ok) ? s->options->penalty : s->Clamp(h->eval.constraints[i]);
}

double Violation(const Evaluation& e) {
  double v = 0.0;
  for (double g : e.constraints) v += std::isnan(g) ? HUGE_VAL : std::max(0.0, g);
  return v;
}

}  // namespace

Algorithm ParseAlgorithm(const std::string& name) {
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string names;
  for (const auto& i : kAlgorithms) {
    if (lower == i.name) return i.algorithm;
    names += std::string(names.empty() ? "" : ", ") + i.name;
  }
  throw UsageError("unknown algorithm '" + name + "' (available: " + names + ")");
}
std::string AlgorithmName(Algorithm a) { return Info(a).name; }
std::string AlgorithmNloptName(Algorithm a) { return Info(a).nlopt_name; }
bool TakesConstraints(Algorithm a) { return Info(a).constraints; }

std::string NloptResultName(int code) {
  switch (code) {
    case NLOPT_FAILURE:
      return "NLOPT_FAILURE";
    case NLOPT_INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case NLOPT_OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case NLOPT_ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case NLOPT_FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case NLOPT_SUCCESS:
      return "NLOPT_SUCCESS";
    case NLOPT_STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case NLOPT_FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case NLOPT_XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case NLOPT_MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case NLOPT_MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    default:
      return "NLOPT_UNKNOWN_RESULT_" + std::to_string(code);
  }
}

OptimizeResult Optimize(const OptimizeOptions& o, const std::function<Evaluation(const std::vector<double>&)>& f) {
  const std::size_t n = o.start.size();
  if (n == 0 || o.lower.size() != n || o.upper.size() != n)
    throw UsageError("Optimize: bounds and start differ in size");
  for (std::size_t i = 0; i < n; ++i) {
    if (!(o.lower[i] < o.upper[i])) throw UsageError("Optimize: a lower bound is not below its upper bound");
    if (!(o.start[i] >= o.lower[i] && o.start[i] <= o.upper[i]))
      throw UsageError("Optimize: the start is outside the bounds");
  }
  if (o.max_evals < 1) throw UsageError("the maximum number of evaluations must be at least 1");
  if (o.num_constraints > 0 && !TakesConstraints(o.algorithm))
    throw UsageError("algorithm " + AlgorithmName(o.algorithm) + " (" + AlgorithmNloptName(o.algorithm) +
                     ") takes no constraints; use cobyla for requirements");
  if (!(o.xtol > 0.0)) throw UsageError("the tolerance xtol must be positive");

  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, void (*)(nlopt_opt)> opt(
      nlopt_create(Info(o.algorithm).nlopt, static_cast<unsigned>(n)), nlopt_destroy);
  if (!opt) throw std::runtime_error("nlopt_create failed");
  State state;
  state.f = &f;
  state.options = &o;
  state.opt = opt.get();
  std::vector<double> xtol(n);
  for (std::size_t i = 0; i < n; ++i) xtol[i] = o.xtol * (o.upper[i] - o.lower[i]);
  auto check = [](nlopt_result r, const char* what) {
    if (r < 0) throw std::runtime_error(std::string("NLopt: ") + what + " failed: " + NloptResultName(r));
  };
  check(nlopt_set_lower_bounds(opt.get(), o.lower.data()), "nlopt_set_lower_bounds");
  check(nlopt_set_upper_bounds(opt.get(), o.upper.data()), "nlopt_set_upper_bounds");
  check(nlopt_set_min_objective(opt.get(), Objective, &state), "nlopt_set_min_objective");
  if (o.num_constraints > 0) {
    const std::vector<double> tol(o.num_constraints, 0.0);
    check(nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(o.num_constraints), Constraints, &state,
                                           tol.data()),
          "nlopt_add_inequality_mconstraint");
  }
  check(nlopt_set_xtol_abs(opt.get(), xtol.data()), "nlopt_set_xtol_abs");
  check(nlopt_set_maxeval(opt.get(), o.max_evals), "nlopt_set_maxeval");

  std::vector<double> x = o.start;
  double fx = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &fx);
  if (state.error) std::rethrow_exception(state.error);

  OptimizeResult out;
  out.nlopt_code = r;
  out.nlopt_code_name = NloptResultName(r);
  out.history = std::move(state.history);
  for (std::size_t i = 0; i < out.history.size(); ++i) {
    const auto& h = out.history[i];
    if (!h.feasible) continue;
    if (out.best < 0 || h.eval.objective < out.history[static_cast<std::size_t>(out.best)].eval.objective)
      out.best = static_cast<std::ptrdiff_t>(i);
  }
  out.best_feasible = out.best >= 0;
  if (out.best < 0) {
    double best_violation = HUGE_VAL;
    for (std::size_t i = 0; i < out.history.size(); ++i) {
      const auto& h = out.history[i];
      if (!h.eval.ok) continue;
      const double v = Violation(h.eval);
      if (out.best < 0 || v < best_violation) {
        out.best = static_cast<std::ptrdiff_t>(i);
        best_violation = v;
      }
    }
  }
  return out;
}

}  // namespace uavmpc::batch
