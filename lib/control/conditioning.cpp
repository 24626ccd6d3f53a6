#include "control/conditioning.hpp"

#include <fmt/format.h>

#include <limits>

#include "core/error.hpp"
#include "core/linalg.hpp"

namespace uavmpc::control {

double SymmetricSpectrum::condition() const {
  return sigma_min > 0 ? sigma_max / sigma_min : std::numeric_limits<double>::infinity();
}

SymmetricSpectrum SymmetricSingularValues(const Matrix& H) {
  const Vector a = linalg::SymmetricEigenvalues(H).cwiseAbs();
  return {a.maxCoeff(), a.minCoeff()};
}

void DemandDefiniteWithZeroMoveWeight(double condition, const char* hessian) {
  if (condition <= kMaxZeroWeightCondition) return;
  throw NumericalError(fmt::format(
      "with a zero move weight {} is not numerically positive definite (condition number {:.3g} > {:.0e}): give "
      "every move weight > 0, or weight the outputs so that every move shows in the cost",
      hessian, condition, kMaxZeroWeightCondition));
}

}  // namespace uavmpc::control
