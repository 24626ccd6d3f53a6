#include "control/conditioning.hpp"

#include "core/linalg.hpp"

#include <limits>

namespace uavmpc::control {

double SymmetricSpectrum::condition() const {
  return sigma_min > 0 ? sigma_max / sigma_min : std::numeric_limits<double>::infinity();
}

SymmetricSpectrum SymmetricSingularValues(const Matrix& H) {
  const Vector a = linalg::SymmetricEigenvalues(H).cwiseAbs();
  return {a.maxCoeff(), a.minCoeff()};
}

}  // namespace uavmpc::control
