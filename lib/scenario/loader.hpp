#pragma once
/// Loading a scenario from YAML: strict (unknown keys are errors with a did-you-mean), every error
/// located as `file:line:col: key.path: what is wrong (got X)`. Overrides `key.path=value` are
/// applied to the YAML tree before validation, so they are checked exactly like the file; an error
/// in an overridden value is located as `--set key.path=value`.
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

/// The effective scenario as YAML, every default filled in; loading it again gives the same scenario.
std::string ToYaml(const Scenario& scenario);

/// The scalar text at a key path (as for `--set`: "a.b[0].c" or a.b.0.c) of a YAML text, or nothing
/// if the path does not exist or does not end at a scalar (a map, a list). For `uavmpc tune`, which
/// reads a parameter's current value from the effective scenario (ToYaml).
std::optional<std::string> ScalarAtKeyPath(const std::string& yaml_text, const std::string& key_path);

/// Levenshtein distance, for did-you-mean suggestions.
int EditDistance(const std::string& a, const std::string& b);

}  // namespace uavmpc::scenario
