#include "mission/flight_plant.hpp"

#include <cmath>
#include <utility>

#include "core/error.hpp"

namespace uavmpc::mission {

FlightPlant::FlightPlant(models::ContinuousLti lateral, Index num_control_inputs, BankSource bank,
                         const FlightParameters& parameters)
    : lateral_(std::move(lateral)),
      nl_(lateral_.num_states()),
      nu_(num_control_inputs),
      bank_(bank),
      parameters_(parameters) {
  if (!(parameters_.airspeed > 0.0) || !std::isfinite(parameters_.airspeed))
    throw InvalidArgument("the airspeed must be > 0 and finite");
  if (!std::isfinite(parameters_.wind_north) || !std::isfinite(parameters_.wind_east))
    throw InvalidArgument("the wind must be finite");
  if (!(parameters_.gravity > 0.0)) throw InvalidArgument("gravity must be > 0");
  if (nu_ < 0 || nu_ > lateral_.num_inputs()) throw InvalidArgument("bad number of control inputs");
  bank_row_x_ = Vector::Zero(nl_);
  bank_row_w_ = Vector::Zero(lateral_.num_inputs());
  if (bank_.kind == BankSource::Kind::kState) {
    if (bank_.index < 0 || bank_.index >= nl_) throw InvalidArgument("the bank state index is out of range");
    bank_row_x_(bank_.index) = bank_.scale;
  } else {
    if (bank_.index < 0 || bank_.index >= lateral_.num_outputs())
      throw InvalidArgument("the bank output index is out of range");
    bank_row_x_ = bank_.scale * lateral_.C().row(bank_.index).transpose();
    bank_row_w_ = bank_.scale * lateral_.D().row(bank_.index).transpose();
  }
}

double FlightPlant::Bank(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w) const {
  return bank_row_x_.dot(x.head(nl_)) + bank_row_w_.dot(w);
}

void FlightPlant::Derivative(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                             Eigen::Ref<Vector> xdot) const {
  const auto& p = parameters_;
  xdot.head(nl_).noalias() = lateral_.A() * x.head(nl_);
  xdot.head(nl_).noalias() += lateral_.B() * w;
  const double psi = x(nl_ + 2);
  xdot(nl_) = p.airspeed * std::cos(psi) + p.wind_north;
  xdot(nl_ + 1) = p.airspeed * std::sin(psi) + p.wind_east;
  xdot(nl_ + 2) = p.gravity / p.airspeed * std::tan(Bank(x, w));
}

void FlightPlant::Output(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                         Eigen::Ref<Vector> y) const {
  y.noalias() = lateral_.C() * x.head(nl_);
  y.noalias() += lateral_.D() * w;
}

void FlightPlant::Jacobian(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& w,
                           Eigen::Ref<Matrix> dfdx, Eigen::Ref<Matrix> dfdw) const {
  const auto& p = parameters_;
  dfdx.topLeftCorner(nl_, nl_) = lateral_.A();
  dfdw.topRows(nl_) = lateral_.B();
  const double psi = x(nl_ + 2);
  dfdx(nl_, nl_ + 2) = -p.airspeed * std::sin(psi);
  dfdx(nl_ + 1, nl_ + 2) = p.airspeed * std::cos(psi);
  const double c = std::cos(Bank(x, w));
  const double sigma = p.gravity / p.airspeed / (c * c);  // d/dφ (g/V) tan φ = (g/V) sec² φ
  dfdx.row(nl_ + 2).head(nl_) = sigma * bank_row_x_.transpose();
  dfdw.row(nl_ + 2) = sigma * bank_row_w_.transpose();
}

void FlightPlant::Record(double, const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>&,
                         Eigen::Ref<Vector> out) const {
  const auto& p = parameters_;
  const double psi = x(nl_ + 2);
  out(0) = x(nl_);
  out(1) = x(nl_ + 1);
  out(2) = psi;
  out(3) = std::atan2(p.airspeed * std::sin(psi) + p.wind_east, p.airspeed * std::cos(psi) + p.wind_north);
}

}  // namespace uavmpc::mission
