#pragma once
/// The report of `uavmpc analyze` as JSON (moved from the app so that `uavmpc tune` can use the
/// loop margins as design indices): time-domain indices of the simulated run (dense output),
/// linear analysis of the unconstrained loop (margins per plant input with the MIL-F-9490D
/// requirement, closed-loop modes) and MIL-F-8785C flying-qualities levels when the scenario
/// declares its lateral states (analysis.flying_qualities). Numbers only; nothing is printed.
#include <string>
#include <vector>

#include "analysis/linear_loop.hpp"
#include "scenario/scenario.hpp"

namespace uavmpc::io {

/// One broken loop of the sampled, unconstrained closed loop, with its margins and its curves on
/// a plotting grid (analysis::LoopFrequencyGrid, the margins' frequencies included).
struct LoopFigure {
  std::string name;    ///< "input delta_a" or "output p"
  std::string at;      ///< "input" | "output"
  std::string signal;  ///< the input or output name
  analysis::LoopMargins margins;
  analysis::LoopResponse response;
  analysis::SisoDiscrete loop;  ///< L(z), for an independent evaluation
};

/// The frequency-domain figures of a scenario (`uavmpc plot --bode`): every loop broken at a plant
/// input (analysis::BreakLoopAtInput) and, for an output-feedback controller, at every plant
/// output it reads (BreakLoopAtOutput; not for a SISO plant, where it equals the input loop). `available` false (with
/// `reason`) for a controller without an equivalent linear model. No simulation is run. Throws ScenarioError (design),
/// NumericalError.
struct LoopFigures {
  std::string scenario, description;
  double sample_time = 0.0;
  bool available = false;
  std::string reason;
  std::vector<LoopFigure> loops;
};
LoopFigures ComputeLoopFigures(const scenario::Scenario& s, int points_per_decade = 200, double lowest_fraction = 1e-3);

/// Everything `analyze` reports, as compact JSON text. `loop_matrices` adds each broken loop's state space. The design
/// warnings of the build are stored in *warnings. Throws ScenarioError (design), NumericalError.
std::string AnalyzeScenario(const scenario::Scenario& s, const std::string& command_line, bool loop_matrices,
                            std::vector<std::string>* warnings);

}  // namespace uavmpc::io
