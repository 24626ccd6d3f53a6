#pragma once
/// Internal to lib/scenario: the checks every scenario text and YAML tree passes before the schema
/// reads it (issue 18, docs/reliability.md): size, UTF-8, nesting, list and string lengths,
/// duplicate and non-scalar mapping keys. Each failure is a ScenarioError at file:line:column.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>

namespace uavmpc::scenario::detail {

/// The first limit + 1 bytes of a file (so that "more than limit" is known without reading a
/// device like /dev/zero forever); nullopt when it cannot be opened. FIFOs (a shell's <(...)) work.
std::optional<std::string> ReadBounded(const std::string& path, std::size_t limit);

/// The text of a scenario (or of a table file): at most limits::kMaxFileBytes, valid UTF-8, and
/// no control characters other than tab, line feed and carriage return.
void CheckText(const std::string& text, const std::string& source);

/// The parsed tree: nesting ≤ limits::kMaxNesting, lists ≤ kMaxListLength, strings ≤
/// kMaxStringBytes, and each mapping key a scalar given once. location names nodes without a
/// mark (made by a --set override); source prefixes the others' line:column.
void CheckTree(const YAML::Node& root, const std::string& source, const std::string& location = "");

}  // namespace uavmpc::scenario::detail
