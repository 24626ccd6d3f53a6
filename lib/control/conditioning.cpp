#include "control/conditioning.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

namespace uavmpc::control {

double SymmetricSpectrum::condition() const {
  return sigma_min > 0 ? sigma_max / sigma_min : std::numeric_limits<double>::infinity();
}

SymmetricSpectrum SymmetricSingularValues(const Matrix& H) {
  const Eigen::SelfAdjointEigenSolver<Matrix> es(H, Eigen::EigenvaluesOnly);
  const Vector a = es.eigenvalues().cwiseAbs();
  return {a.maxCoeff(), a.minCoeff()};
}

}  // namespace uavmpc::control
