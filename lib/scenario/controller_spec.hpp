#pragma once
/// The controller registry: `ControllerSpec` is the scenario's controller, one alternative per
/// `controller.type`. This list is the registry's only table; each alternative's row (its keys,
/// checks, emission, design, summary extras) lives in lib/scenario/controllers/<type>.hpp and
/// src/controllers/<type>.cpp (see controllers/controller_row.hpp and docs/scenario-schema.md "Adding a controller
/// type"). The order is the order of "available: …" in the unknown-type message.
#include <limits>
#include <string>
#include <string_view>
#include <variant>

#include "scenario/controllers/dmc.hpp"
#include "scenario/controllers/laguerre.hpp"
#include "scenario/controllers/lq.hpp"
#include "scenario/controllers/mpc.hpp"
#include "scenario/controllers/path_mpc.hpp"
#include "scenario/controllers/pid.hpp"

namespace uavmpc::scenario {

using ControllerSpec = std::variant<DmcSpec, LaguerreSpec, MpcSpec, LqrSpec, RhlqSpec, PidSpec, PathMpcSpec>;

/// The `controller.type` name of the alternative held ("dmc", "laguerre", …).
std::string_view ControllerType(const ControllerSpec& spec);
/// The limits the controller enforces, per input or output name (empty for lqr, rhlq, pid, whose
/// input limits are a saturation, not predicted constraints).
const SignalLimitsMap& ControllerLimits(const ControllerSpec& spec);
/// The position limits every controller type puts on one input's command: the predicted
/// constraints of mpc, dmc, laguerre and path_mpc (their first-move value), the saturation of lqr,
/// rhlq and pid (u_min/u_max). ±inf where the scenario gives none.
struct InputRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};
/// The limits of `input` on the controller's command (see InputRange).
InputRange CommandLimits(const ControllerSpec& spec, const std::string& input);
/// The fallback policy of its QP (lqr, rhlq and pid solve none and report the default, hold).
control::QpFallback ControllerFallback(const ControllerSpec& spec);

}  // namespace uavmpc::scenario
