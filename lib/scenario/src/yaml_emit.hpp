#pragma once
/// Internal to lib/scenario: the emitter's fast path for scalars ToYaml writes by the hundred.
///
/// yaml-cpp decides for every string it emits whether it may stay plain by running its scanner's
/// regular expressions over each character (Utils::ComputeStringFormat). For the effective
/// scenario of a sweep point (keys, numbers, names) that test cost about a quarter of the point's
/// instructions (callgrind, docs/performance.md "Sweeps"). `e << YamlText{s}` writes exactly what
/// `e << s` writes, and skips the test when s is one of the strings the test is certain to pass:
/// 1..1024 characters from [A-Za-z0-9_.+-/()] and the blank, not the null word "null" / "Null" /
/// "NULL", not a lone "-", no blank first, last or after an opening "-". Such a string is a plain
/// scalar in block and flow context alike (no indicator, no ':' '#' ',' '[' ']' '{' '}' '?', no
/// tab or line break), so yaml-cpp writes it verbatim. Everything else goes through yaml-cpp's
/// own test (tests/unit/scenario/test_scenario_emit.cpp compares both paths in six contexts).
/// The emitters here keep yaml-cpp's default string format (no YAML::DoubleQuoted and the like),
/// which the fast path assumes.
#include <yaml-cpp/yaml.h>

#include <string>

namespace uavmpc::scenario::detail {

/// A scalar to emit; see the file comment.
struct YamlText {
  std::string text;
  /// The caller knows the scalar goes into block context (a value or key of a block map, an item
  /// of a block list): then a sentence such as a description takes the fast path too. Its rule
  /// there: the first character as above, then any printable ASCII character but ':' and '#' (the
  /// only two that end a plain scalar in block context, after or before a blank), no blank last.
  bool block_context = false;
};

/// True when text takes the fast path (it is certainly a plain scalar for yaml-cpp), in any
/// context or, with block_context, in block context.
bool IsCertainlyPlain(const std::string& text, bool block_context = false);

YAML::Emitter& operator<<(YAML::Emitter& e, const YamlText& s);

std::string Num(double v);  ///< shortest round-trip text; ±inf as .inf / -.inf (emit.cpp)

/// A number as ToYaml writes it: Num(v) through the fast path.
inline YamlText YamlNum(double v) { return {Num(v)}; }

}  // namespace uavmpc::scenario::detail
