#include "sim/lti_plant.hpp"

#include "core/error.hpp"
#include "models/discretize.hpp"

namespace uavmpc::sim {
namespace {

class ExactLtiPropagator final : public StepPropagator {
 public:
  explicit ExactLtiPropagator(const models::ContinuousLti& model) : zoh_(model) {}
  void Advance(double, double h, const Eigen::Ref<const Vector>& w, Eigen::Ref<Vector> x) override {
    zoh_.Advance(h, w, x);
    ++steps_;
  }
  long steps() const override { return steps_; }
  long exponentials() const override { return zoh_.computed(); }
  bool exact() const override { return true; }

 private:
  models::ZohCache zoh_;
  long steps_ = 0;
};

}  // namespace

LtiPlant::LtiPlant(models::ContinuousLti model, Index num_control_inputs)
    : model_(std::move(model)), nu_(num_control_inputs) {
  UAVMPC_DEMAND(nu_ >= 0 && nu_ <= model_.num_inputs(), "num_control_inputs must lie within the model's inputs");
}

void LtiPlant::Derivative(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                          Eigen::Ref<Vector> xdot) const {
  xdot.noalias() = model_.A() * x;  // ẋ = A x + B w
  xdot.noalias() += model_.B() * w;
}

void LtiPlant::Output(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                      Eigen::Ref<Vector> y) const {
  y.noalias() = model_.C() * x;  // y = C x + D w
  y.noalias() += model_.D() * w;
}

void LtiPlant::Jacobian(double, const Eigen::Ref<const Vector>&, const Eigen::Ref<const Vector>&,
                        Eigen::Ref<Matrix> dfdx, Eigen::Ref<Matrix> dfdw) const {
  dfdx = model_.A();
  dfdw = model_.B();
}

std::unique_ptr<StepPropagator> LtiPlant::MakeStepPropagator(double) const {
  return std::make_unique<ExactLtiPropagator>(model_);
}

}  // namespace uavmpc::sim
