#include "mission/hooks.hpp"

#include <algorithm>
#include <cmath>

namespace uavmpc::mission {

void WritePathErrors(const guidance::TrackPoint& track, double psi, Eigen::Ref<Vector> out) {
  out(0) = track.cross_track;
  out(1) = guidance::WrapPi(psi - track.course);
  out(2) = track.s;
}

L1GuidanceHook::L1GuidanceHook(guidance::Path path, const L1HookSettings& settings)
    : tracker_(std::move(path), settings.tracker), l1_(settings.l1), settings_(settings) {}

void L1GuidanceHook::Reset() {
  tracker_.Reset(0);
  l1_.Reset();
  last_ = guidance::L1Command();
  started_ = false;
  last_t_ = 0.0;
}

void L1GuidanceHook::OnSample(Index, double t, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix> reference,
                              Eigen::Ref<Vector> out) {
  const Index i = settings_.north_index;
  const guidance::Vec2 p(x(i), x(i + 1));
  const double psi = x(i + 2);
  const guidance::Vec2 vg = guidance::GroundVelocity(psi, settings_.airspeed, settings_.wind);
  const double dt = started_ ? t - last_t_ : 0.0;
  started_ = true;
  last_t_ = t;
  const guidance::TrackPoint& track = tracker_.Update(p);
  if (track.complete && track.kind == guidance::PathSegment::Kind::kLine) {
    // Past the end of an open route: keep flying the last leg, extended (no turn back to it).
    const guidance::Vec2 dir = (track.segment_end - track.segment_start).normalized();
    const guidance::Vec2 far = track.segment_end + dir * (1e3 + 1e3 * std::max(1.0, (p - track.segment_end).norm()));
    last_ = l1_.Line(p, vg, track.segment_start, far, dt);
  } else {
    last_ = l1_.Update(p, vg, track, dt);
  }
  reference.row(settings_.bank_output).setConstant(last_.bank / settings_.bank_scale);
  WritePathErrors(track, psi, out);
  out(3) = last_.bank;
}

SeparationHook::SeparationHook(std::vector<NamedRegion> obstacles, std::vector<NamedIntruder> intruders,
                               Index north_index)
    : obstacles_(std::move(obstacles)), intruders_(std::move(intruders)), north_index_(north_index) {}

std::vector<std::string> SeparationHook::columns() const {
  std::vector<std::string> c;
  for (const auto& o : obstacles_) c.push_back("separation_" + o.name);
  for (const auto& i : intruders_) c.push_back("separation_" + i.name);
  return c;
}

void SeparationHook::OnSample(Index, double t, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix>,
                              Eigen::Ref<Vector> out) {
  const guidance::Vec2 p(x(north_index_), x(north_index_ + 1));
  Index j = 0;
  for (const auto& o : obstacles_) out(j++) = o.region.SignedDistance(p);
  for (const auto& i : intruders_) out(j++) = (p - i.intruder.PositionAt(t)).norm() - i.intruder.radius() - i.margin;
}

}  // namespace uavmpc::mission
