#pragma once
/// The open-loop "controller" of the simulator tests (tests/unit/sim): it plays a prescribed input
/// sequence u_k(i) = f(k, i) and records every measurement and reference window the loop hands it.
#include <functional>
#include <utility>
#include <vector>

#include "control/controller.hpp"

namespace uavmpc::test_support {

class Playback final : public control::Controller {
 public:
  /// nu inputs, ny outputs, `preview` reference columns after the current one.
  Playback(double dt, Index nu, Index ny, std::function<double(int, int)> f, int preview = 0)
      : dt_(dt), ny_(ny), preview_(preview), f_(std::move(f)), u_(Vector::Zero(nu)) {}
  double sample_period() const override { return dt_; }
  Index num_inputs() const override { return u_.size(); }
  Index num_outputs() const override { return ny_; }
  int preview_length() const override { return preview_; }
  const Vector& Step(const Eigen::Ref<const Vector>& y, const Eigen::Ref<const Matrix>& r,
                     const Eigen::Ref<const Vector>&) override {
    measured.push_back(y);
    windows.emplace_back(r);
    for (Index i = 0; i < u_.size(); ++i) u_(i) = f_(k_, static_cast<int>(i));
    ++k_;
    return u_;
  }
  const control::StepInfo& last_step() const override { return info_; }

  std::vector<Vector> measured;  ///< y_m(t_k) as received, one per step
  std::vector<Matrix> windows;   ///< the reference window r(t_k … t_{k+P}), one per step

 private:
  double dt_;
  Index ny_;
  int preview_;
  std::function<double(int, int)> f_;
  Vector u_;
  int k_ = 0;
  control::StepInfo info_;
};

}  // namespace uavmpc::test_support
