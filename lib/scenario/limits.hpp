#pragma once
/// The resource limits of a scenario (docs/reliability.md, "Limits"). Each is checked by the loader
/// before anything of that size is allocated, and exceeding one is a ScenarioError naming the file,
/// line, key and the limit. They are far above any UAV design (the paper's: N = 60, P = 50, two
/// states) and keep the worst case of a run within a few GB and minutes, never a crash or a hang.
#include <cstddef>

namespace uavmpc::scenario::limits {

inline constexpr std::size_t kMaxFileBytes = 4u << 20;  ///< a scenario file (YAML), and a table file (CSV)
inline constexpr std::size_t kMaxNesting = 32;          ///< YAML nesting depth (maps and lists)
inline constexpr std::size_t kMaxListLength = 100000;   ///< elements of one YAML list
inline constexpr std::size_t kMaxStringBytes = 4096;    ///< one YAML string (names, units, descriptions, paths)
inline constexpr std::size_t kMaxTableRows = 1000000;   ///< rows of a table file
inline constexpr double kMaxMagnitude = 1e15;           ///< |x| of any finite number (.inf where allowed)
inline constexpr int kMaxStates = 400;                  ///< states of a plant, a model or a filter
inline constexpr int kMaxSignals = 64;                  ///< inputs, outputs, disturbances
inline constexpr int kMaxHorizon = 5000;                ///< model, prediction or control horizon [samples]
inline constexpr int kMaxLaguerreTerms = 200;           ///< Laguerre functions per input
inline constexpr double kMaxSamples = 2e6;              ///< samples of one run (duration / sample_time)
inline constexpr double kMaxDelaySamples = 1e5;         ///< a dead time or input delay over the sample time

}  // namespace uavmpc::scenario::limits
