#pragma once
/// The outer loop and the recorders of a flight-path mission (issue 11), as simulator sample hooks
/// (sim::SampleHook): they run at every sample t_k after the measurement and before the controller
/// and see the plant's true state (ideal navigation). The state layout is mission::FlightPlant's:
/// x = [x_lat; n; e; ψ], north at index `north_index`.
///
/// L1GuidanceHook — the baseline cascade flown by ArduPilot and PX4: a guidance::PathTracker follows
/// the progress along the path, guidance::L1Guidance (S. Park, J. Deyst & J. P. How, AIAA 2004-4900,
/// in ArduPilot's form; docs/guidance.md §3) turns the position and the ground velocity
///   v_g = V (cos ψ, sin ψ) + w
/// into a bank command φ_cmd = clip(atan(a_cmd/g), ±φ_max), and the hook writes φ_cmd (in the bank
/// output's unit) into every column of the bank output's row of the reference window: the inner
/// loop (PID, LQR, Laguerre, MPC) tracks it as a constant over its preview. After the last waypoint
/// of an open route the aircraft keeps flying the last leg, extended (ArduPilot would loiter or
/// return; the mission metrics stop at completion). Recorded columns:
///   cross_track [m]      e_y, + right of the path (PathTracker, the active segment's line/circle)
///   heading_error [rad]  e_ψ = wrap(ψ − χ_p) ∈ (−π, π], χ_p the path course at the foot point
///   along_track [m]      s within the lap (PathTracker)
///   bank_command [rad]   φ_cmd
///
/// SeparationHook — for each static keep-out region and each intruder, the column
///   separation_<name> [m] = the signed distance from the aircraft to the region's boundary, its
///   margin included (> 0 outside, < 0 inside): guidance::KeepOutRegion::SignedDistance; an intruder's
///   region is its protected-zone disc at t_k, so its separation is ‖p − p_i(t_k)‖ − (R_i + m).
/// No avoidance: it only records (the L1 baseline has none, by design: issue 11 item 4).
#include <memory>
#include <string>
#include <vector>

#include "guidance/keep_out.hpp"
#include "guidance/l1.hpp"
#include "guidance/path.hpp"
#include "sim/plant.hpp"

namespace uavmpc::mission {

struct L1HookSettings {
  Index north_index = 0;    ///< index of north in the plant state (east, ψ follow)
  Index bank_output = 0;    ///< the row of the reference window to write
  double bank_scale = 1.0;  ///< the bank output's unit in rad (1: rad, π/180: deg)
  double airspeed = 19.0;   ///< V [m/s]
  guidance::Vec2 wind = guidance::Vec2::Zero();
  guidance::L1Parameters l1;
  guidance::TrackerOptions tracker;
};

/// The path-error columns both the L1 hook and the path MPC's state tap record, from the tracker's
/// answer and the heading ψ [rad]: out(0) = e_y [m], out(1) = wrap(ψ − χ_p) [rad], out(2) = s [m].
void WritePathErrors(const guidance::TrackPoint& track, double psi, Eigen::Ref<Vector> out);

class L1GuidanceHook : public sim::SampleHook {
 public:
  L1GuidanceHook(guidance::Path path, const L1HookSettings& settings);
  std::vector<std::string> columns() const override {
    return {"cross_track", "heading_error", "along_track", "bank_command"};
  }
  void Reset() override;
  void OnSample(Index k, double t, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix> reference,
                Eigen::Ref<Vector> out) override;
  const guidance::PathTracker& tracker() const { return tracker_; }
  const guidance::L1Command& last_command() const { return last_; }

 private:
  guidance::PathTracker tracker_;
  guidance::L1Guidance l1_;
  L1HookSettings settings_;
  guidance::L1Command last_;
  double last_t_ = 0.0;
  bool started_ = false;
};

/// A named obstacle or intruder for SeparationHook.
struct NamedRegion {
  std::string name;
  guidance::KeepOutRegion region = guidance::KeepOutRegion::Disc(guidance::Vec2::Zero(), 1.0);
};
struct NamedIntruder {
  std::string name;
  guidance::Intruder intruder = guidance::Intruder::ConstantVelocity(guidance::Vec2::Zero(), guidance::Vec2::Zero());
  double margin = 0.0;  ///< [m], added to the protected-zone radius
};

class SeparationHook : public sim::SampleHook {
 public:
  SeparationHook(std::vector<NamedRegion> obstacles, std::vector<NamedIntruder> intruders, Index north_index);
  std::vector<std::string> columns() const override;
  void OnSample(Index k, double t, const Eigen::Ref<const Vector>& x, Eigen::Ref<Matrix> reference,
                Eigen::Ref<Vector> out) override;

 private:
  std::vector<NamedRegion> obstacles_;
  std::vector<NamedIntruder> intruders_;
  Index north_index_;
};

}  // namespace uavmpc::mission
