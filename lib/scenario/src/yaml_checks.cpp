#include "yaml_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <map>
#include <utility>
#include <vector>

#include "core/text.hpp"
#include "scenario/limits.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario::detail {
namespace {

/// Line and column (1-based, columns in bytes) of byte offset pos.
std::string At(const std::string& source, const std::string& text, std::size_t pos) {
  std::size_t line = 1, start = 0;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i)
    if (text[i] == '\n') ++line, start = i + 1;
  return fmt::format("{}:{}:{}", source, line, pos - start + 1);
}

/// Length of the valid UTF-8 sequence at text[i], or 0 (RFC 3629: no overlongs, no surrogates,
/// nothing above U+10FFFF).
std::size_t Utf8Length(const std::string& text, std::size_t i) {
  auto byte = [&](std::size_t k) { return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u; };
  const unsigned c = byte(i);
  auto cont = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) { return byte(k) >= lo && byte(k) <= hi; };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(i + 1) ? 2 : 0;
  if (c == 0xE0) return cont(i + 1, 0xA0) && cont(i + 2) ? 3 : 0;
  if (c == 0xED) return cont(i + 1, 0x80, 0x9F) && cont(i + 2) ? 3 : 0;
  if (c >= 0xE1 && c <= 0xEF) return cont(i + 1) && cont(i + 2) ? 3 : 0;
  if (c == 0xF0) return cont(i + 1, 0x90) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  if (c >= 0xF1 && c <= 0xF3) return cont(i + 1) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  if (c == 0xF4) return cont(i + 1, 0x80, 0x8F) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  return 0;
}

std::string Kind(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "null";
}

}  // namespace

std::optional<std::string> ReadBounded(const std::string& path, std::size_t limit) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return std::nullopt;
  std::string text;
  char buffer[1 << 16];
  std::size_t n = 0;
  while (text.size() <= limit && (n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
    text.append(buffer, std::min(n, limit + 1 - text.size()));
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return std::nullopt;  // e.g. a directory
  return text;
}

void CheckText(const std::string& text, const std::string& source) {
  if (text.size() > limits::kMaxFileBytes)
    throw ScenarioError(source, "",
                        fmt::format("the file has {} bytes; a scenario or table file has at most {} "
                                    "(docs/reliability.md, Limits)",
                                    text.size(), limits::kMaxFileBytes));
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
      throw ScenarioError(At(source, text, i), "", fmt::format("a control character (byte 0x{:02x}) in the text", c));
    const std::size_t n = Utf8Length(text, i);
    if (n == 0)
      throw ScenarioError(At(source, text, i), "",
                          fmt::format("the text is not valid UTF-8 (byte 0x{:02x}); save the file as UTF-8", c));
    i += n;
  }
}

namespace {
/// No tag, the non-specific ones ("?" plain, "!" quoted) or a standard one (!!str, !!int, …):
/// a local tag such as `!/s` makes yaml-cpp read the value as empty while it looks like text
/// (a fuzzer finding: `unit: !/s` loaded as "" and the emitted scenario did not load back).
bool IsPlainTag(const std::string& tag) {
  return tag.empty() || tag == "?" || tag == "!" || tag.rfind("tag:yaml.org,2002:", 0) == 0;
}
}  // namespace

void CheckTree(const YAML::Node& root, const std::string& source, const std::string& location) {
  auto where = [&](const YAML::Node& n, const YAML::Mark& fallback) {
    const YAML::Mark m = n.Mark().line >= 0 ? n.Mark() : fallback;
    if (m.line < 0) return location.empty() ? source : location;
    return fmt::format("{}:{}:{}", source, m.line + 1, m.column + 1);
  };
  struct Item {
    YAML::Node node;
    std::string path;
    std::size_t depth;
    YAML::Mark parent;
  };
  std::vector<Item> stack{{root, "", 0, YAML::Mark()}};  // iterative: the depth is what is checked
  while (!stack.empty()) {
    Item it = std::move(stack.back());
    stack.pop_back();
    const YAML::Node& n = it.node;
    const std::string shown = it.path.empty() ? "the scenario" : it.path;
    if (it.depth > limits::kMaxNesting)
      throw ScenarioError(
          where(n, it.parent), Abbreviate(it.path, 200),
          fmt::format("nested more than {} levels deep (docs/reliability.md, Limits)", limits::kMaxNesting));
    if (!IsPlainTag(n.Tag()))
      throw ScenarioError(where(n, it.parent), Abbreviate(it.path, 200),
                          "a YAML tag (" + Abbreviate(n.Tag(), 40) +
                              ") is not supported: remove it, or quote a value that starts with '!'");
    if (n.IsScalar()) {
      if (n.Scalar().size() > limits::kMaxStringBytes)
        throw ScenarioError(where(n, it.parent), Abbreviate(it.path, 200),
                            fmt::format("a value of {} bytes; a string has at most {} (docs/reliability.md, Limits)",
                                        n.Scalar().size(), limits::kMaxStringBytes));
    } else if (n.IsSequence()) {
      if (n.size() > limits::kMaxListLength)
        throw ScenarioError(where(n, it.parent), Abbreviate(it.path, 200),
                            fmt::format("a list of {} elements; a list has at most {} (docs/reliability.md, Limits)",
                                        n.size(), limits::kMaxListLength));
      std::size_t k = 0;
      for (const auto& child : n)
        stack.push_back({child, it.path + "[" + std::to_string(k++) + "]", it.depth + 1, n.Mark()});
    } else if (n.IsMap()) {
      if (n.size() > limits::kMaxListLength)
        throw ScenarioError(where(n, it.parent), Abbreviate(it.path, 200),
                            fmt::format("a map of {} keys; a map has at most {} (docs/reliability.md, Limits)",
                                        n.size(), limits::kMaxListLength));
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : n) {
        const YAML::Node& key = kv.first;
        if (!key.IsScalar())
          throw ScenarioError(where(key, n.Mark()), Abbreviate(shown, 200),
                              "a key must be a plain name, not " + Kind(key) + " (a list or map used as a key)");
        if (!IsPlainTag(key.Tag()))
          throw ScenarioError(where(key, n.Mark()), Abbreviate(shown, 200),
                              "a YAML tag (" + Abbreviate(key.Tag(), 40) + ") on a key is not supported: remove it");
        const std::string& name = key.Scalar();
        if (name.size() > limits::kMaxStringBytes)
          throw ScenarioError(where(key, n.Mark()), Abbreviate(shown, 200),
                              fmt::format("a key of {} bytes; a string has at most {} (docs/reliability.md, Limits)",
                                          name.size(), limits::kMaxStringBytes));
        const auto [first, inserted] = seen.emplace(name, key.Mark());
        if (!inserted)
          throw ScenarioError(
              where(key, n.Mark()), Abbreviate(shown, 200),
              "the key '" + Abbreviate(name) + "' is given twice" +
                  (first->second.line >= 0 ? fmt::format(" (first at line {})", first->second.line + 1) : "") +
                  "; YAML forbids duplicate keys: keep one");
        stack.push_back({kv.second, it.path.empty() ? name : it.path + "." + name, it.depth + 1, key.Mark()});
      }
    }
  }
}

}  // namespace uavmpc::scenario::detail
