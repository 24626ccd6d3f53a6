#pragma once
/// Loading a scenario from YAML: strict (unknown keys are errors with a did-you-mean), every error
/// located as `file:line:col: key.path: what is wrong (got X)`. Overrides `key.path=value` are
/// applied to the YAML tree before validation, so they are checked exactly like the file; an error
/// in an overridden value is located as `--set key.path=value`.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace uavmpc::scenario {

class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string location, std::string path, std::string message);
  const std::string& location() const { return location_; }
  const std::string& path() const { return path_; }
  const std::string& message() const { return message_; }

 private:
  std::string location_, path_, message_;
};

/// Reads, applies the overrides ("a.b.c=value", value parsed as YAML), validates. Throws ScenarioError.
Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides = {});
/// The text of a scenario file (for LoadScenarioText with changing overrides: sweeps, tune).
/// Throws ScenarioError "cannot open the scenario file" located at the path.
std::string ReadScenarioText(const std::string& path);
Scenario LoadScenarioText(const std::string& text, const std::string& source_name,
                          const std::vector<std::string>& overrides = {});

/// One scenario text loaded many times with new values for the same override keys (sweep points,
/// tune evaluations). The text is parsed into a YAML tree once, and each Load applies its
/// overrides to that tree in place and validates it. Overriding the same key paths in the same
/// order as the call before leaves the tree a fresh parse plus these overrides would give (each
/// override replaces the whole node at its path; a map an override created exists again after the
/// first), so Load(o) returns exactly LoadScenarioText(text, source_name, o), errors included
/// (tests/unit/scenario/test_scenario_loader.cpp). Another key list, an error, and every
/// kLoadsPerParse-th call parse the text again: yaml-cpp keeps every node a tree was given until
/// the tree goes, so memory stays flat in the number of calls. Parsing the text was 18 % of a
/// sweep point's instructions (docs/performance.md, "Sweeps"). Not thread-safe: one per thread.
class ScenarioLoader {
 public:
  static constexpr int kLoadsPerParse = 256;
  ScenarioLoader(std::string text, std::string source_name);
  ~ScenarioLoader();
  ScenarioLoader(ScenarioLoader&&) noexcept;
  ScenarioLoader& operator=(ScenarioLoader&&) noexcept;
  /// Throws ScenarioError, as LoadScenarioText.
  Scenario Load(const std::vector<std::string>& overrides);

 private:
  struct Tree;
  std::string text_, source_;
  std::unique_ptr<Tree> tree_;
};

/// The effective scenario as YAML, every default filled in; loading it again gives the same scenario.
std::string ToYaml(const Scenario& scenario);

/// The scalar text at a key path (as for `--set`: "a.b[0].c" or a.b.0.c) of a YAML text, or nothing
/// if the path does not exist or does not end at a scalar (a map, a list). For `uavmpc tune`, which
/// reads a parameter's current value from the effective scenario (ToYaml).
std::optional<std::string> ScalarAtKeyPath(const std::string& yaml_text, const std::string& key_path);

/// Levenshtein distance, for did-you-mean suggestions.
int EditDistance(const std::string& a, const std::string& b);

}  // namespace uavmpc::scenario
