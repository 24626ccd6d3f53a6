#pragma once
/// Sweep grids: the parameter axes of `uavmpc sweep` and their Cartesian product.
///
/// Grid spec (one `--grid` argument, or one line of a sweep file):  KEY=ELEMENT[,ELEMENT...]
///  * KEY is a scenario key path as for `--set` (`controller.move_weight`, `disturbances[0].signal.value`).
///  * Elements are separated by top-level commas: commas inside [...], {...} or quotes do not split,
///    so `controller.control_horizon=[1,2],[2,3]` has two values, `[1,2]` and `[2,3]`. If the value
///    contains a top-level ';', elements are separated by ';' instead (and commas never split), for
///    values whose YAML has a top-level comma.
///  * Each element is a YAML value (passed to the scenario loader exactly like `--set KEY=value`), or
///    a range START:STEP:STOP of three numbers, expanded like MATLAB's colon operator: START,
///    START+STEP, ... up to and including STOP within a tolerance (0.1:0.1:1 gives 10 values,
///    10:-5:0 gives 10,5,0). Decimal literals are expanded in exact decimal arithmetic, so the values
///    print as written (0.3, not 0.30000000000000004) and integer ranges stay integers; numbers in
///    exponent notation are expanded in floating point with a relative tolerance of 1e-10 steps and
///    printed in the shortest form that reads back to the same double.
///  * Lists and ranges mix: `controller.prediction_horizon=5,10:10:50,100`.
/// Errors (GridError) quote the spec and say what is wrong.
///
/// Sweep file: one grid spec per line; blank lines and lines starting with '#' are ignored.
///
/// Point order: the axes in the order given, the LAST axis varying fastest (like nested loops, or
/// Python's itertools.product). Point i's value on axis a is the mixed-radix digit of i.
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavmpc::batch {

/// A command-line usage error of a batch command (the app reports it with exit code 64): a
/// malformed grid or sweep file, a sweep directory that is not empty, a --resume that does not
/// match the sweep in the directory, an unknown plot column.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A malformed grid spec or sweep file.
class GridError : public UsageError {
 public:
  using UsageError::UsageError;
};

struct GridAxis {
  std::string key;                  ///< scenario key path
  std::vector<std::string> values;  ///< YAML texts, in order
};

/// text without leading and trailing spaces, tabs, CR and LF.
std::string Trim(const std::string& text);
/// A finite plain number (the whole text after Trim: digits, '.', sign, exponent; no hex floats, no
/// "inf"/"nan"), or nothing. Shared by the grid ranges and `tune`'s parameter specifications.
std::optional<double> ParseNumber(const std::string& text);

/// Parses one spec (see above). Throws GridError naming the spec.
GridAxis ParseGridSpec(const std::string& spec);

/// Splits VALUES into elements (top-level commas, or ';' when present). Throws GridError on
/// unbalanced brackets or quotes, or an empty element.
std::vector<std::string> SplitGridValues(const std::string& values);

/// If text is START:STEP:STOP (three numbers), returns true and appends the expanded values.
/// Throws GridError for a zero step, a step pointing away from STOP, or more than kMaxAxisValues values.
bool ExpandRange(const std::string& text, std::vector<std::string>& out);

/// Parses a sweep file's text (one spec per line, '#' comments). Errors name source:line.
std::vector<GridAxis> ParseSweepFile(const std::string& text, const std::string& source);

inline constexpr std::size_t kMaxAxisValues = 1000000;
inline constexpr std::size_t kMaxPoints = 100000000;

/// The Cartesian product of the axes. Point values are computed from the index (nothing per point
/// is stored), so memory does not grow with the number of points.
class Grid {
 public:
  Grid() = default;
  /// Throws GridError for duplicate keys, an axis without values, or more than kMaxPoints points.
  explicit Grid(std::vector<GridAxis> axes);

  const std::vector<GridAxis>& axes() const { return axes_; }
  std::size_t num_points() const { return num_points_; }
  /// The value index on each axis of point `index` (last axis fastest).
  std::vector<std::size_t> Digits(std::size_t index) const;
  /// The `key=value` overrides of point `index`, one per axis.
  std::vector<std::string> Overrides(std::size_t index) const;
  /// The values of point `index`, one per axis.
  std::vector<std::string> Values(std::size_t index) const;

 private:
  std::vector<GridAxis> axes_;
  std::size_t num_points_ = 1;  ///< an empty grid has one point (the scenario itself)
};

}  // namespace uavmpc::batch
