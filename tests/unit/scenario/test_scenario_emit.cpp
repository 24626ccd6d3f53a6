// The emitter's fast path for plain scalars (lib/scenario/src/yaml_emit.hpp) against yaml-cpp's
// own Emitter::Write: the same bytes for every string, in every context ToYaml writes scalars in.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "scenario/src/yaml_emit.hpp"

using uavmpc::scenario::detail::IsCertainlyPlain;
using uavmpc::scenario::detail::YamlText;

namespace {

enum class Context { kBlockMapKey, kBlockMapValue, kBlockSeq, kFlowSeq, kFlowMapKey, kFlowMapValue };
const Context kContexts[] = {Context::kBlockMapKey, Context::kBlockSeq,   Context::kBlockMapValue,
                             Context::kFlowSeq,     Context::kFlowMapKey, Context::kFlowMapValue};

/// A small document with s written twice in context c, by write (yaml-cpp's `e << s`, or the
/// fast path), between neighbours that exercise the emitter's spacing.
template <typename Write>
std::string Document(Context c, Write write) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "a" << YAML::Value;
  switch (c) {
    case Context::kBlockMapKey:
      e << YAML::BeginMap;
      write(e);
      e << YAML::Value << 1;
      write(e);
      e << YAML::Value << YAML::BeginMap << YAML::Key << "x" << YAML::Value << 2 << YAML::EndMap << YAML::EndMap;
      break;
    case Context::kBlockMapValue:
      e << YAML::BeginMap << YAML::Key << "k" << YAML::Value;
      write(e);
      e << YAML::Key << "m" << YAML::Value;
      write(e);
      e << YAML::EndMap;
      break;
    case Context::kBlockSeq:
      e << YAML::BeginSeq;
      write(e);
      e << 3;
      write(e);
      e << YAML::EndSeq;
      break;
    case Context::kFlowSeq:
      e << YAML::Flow << YAML::BeginSeq;
      write(e);
      e << 4;
      write(e);
      e << YAML::EndSeq;
      break;
    case Context::kFlowMapKey:
      e << YAML::Flow << YAML::BeginMap;
      write(e);
      e << YAML::Value << 5;
      write(e);
      e << YAML::Value << YAML::Flow << YAML::BeginSeq << 6 << YAML::EndSeq << YAML::EndMap;
      break;
    case Context::kFlowMapValue:
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "k" << YAML::Value;
      write(e);
      e << YAML::Key << "m" << YAML::Value;
      write(e);
      e << YAML::EndMap;
      break;
  }
  e << YAML::Key << "b" << YAML::Value << "end" << YAML::EndMap;
  REQUIRE(e.good());
  return e.c_str();
}

bool IsBlock(Context c) {
  return c == Context::kBlockMapKey || c == Context::kBlockMapValue || c == Context::kBlockSeq;
}

void RequireSameAsYamlCpp(const std::string& s) {
  for (const Context c : kContexts)
    for (const bool block : {false, true}) {
      if (block && !IsBlock(c)) continue;  // the caller promises block context
      const std::string library = Document(c, [&](YAML::Emitter& e) { e << s; });
      const std::string fast = Document(c, [&](YAML::Emitter& e) { e << YamlText{s, block}; });
      INFO("string '" << s << "', context " << static_cast<int>(c) << (block ? " (block promised)" : "")
                      << "\nyaml-cpp:\n"
                      << library << "\nfast path:\n"
                      << fast);
      REQUIRE(fast == library);
    }
}

}  // namespace

TEST_CASE("The emitter fast path writes what yaml-cpp writes, chosen cases", "[scenario][emit]") {
  const std::vector<std::string> cases = {"p",
                                          "delta_a",
                                          "deg/s",
                                          "1e-11",
                                          "-.inf",
                                          ".inf",
                                          "-1.5",
                                          "+3",
                                          "0.0502",
                                          "1.1965e+20",
                                          "dmc",
                                          "Paper Fig. 4",
                                          "-",
                                          "--",
                                          "-x",
                                          "- x",
                                          "-1",
                                          "null",
                                          "Null",
                                          "NULL",
                                          "nULL",
                                          "~",
                                          "",
                                          " ",
                                          "a ",
                                          " a",
                                          "a  b",
                                          "(a)",
                                          "a (b) c",
                                          "true",
                                          "no",
                                          "0x1F",
                                          "1_000",
                                          "a/b/c",
                                          ".",
                                          "..",
                                          "...",
                                          "---",
                                          "a-",
                                          "a.",
                                          "_",
                                          "a:b",
                                          "a: b",
                                          "a #b",
                                          "a#b",
                                          "a,b",
                                          "[a]",
                                          "{a}",
                                          "?a",
                                          "? a",
                                          "a?",
                                          "'a'",
                                          "\"a\"",
                                          "a\tb",
                                          "a\nb",
                                          "é",
                                          "!a",
                                          "&a",
                                          "*a",
                                          "|a",
                                          ">a",
                                          "%a",
                                          "@a",
                                          "`a",
                                          std::string(1024, 'x'),
                                          std::string(1025, 'x')};
  for (const auto& s : cases) RequireSameAsYamlCpp(s);
  // The fast path is taken where it matters (numbers, keys, names, units, a sentence without a comma).
  for (const char* s : {"p", "deg/s", "1e-11", "-.inf", "-1.5", "Paper Fig. 4 - roll-rate DMC (legacy cmpc)"})
    CHECK(IsCertainlyPlain(s));
  for (const char* s : {"", "-", "null", "- x", " a", "a ", "a: b", "a,b", "é", "a#b"})
    CHECK_FALSE(IsCertainlyPlain(s));
  // In block context a sentence with commas and brackets is plain too; ':' and '#' never take the fast path.
  CHECK(IsCertainlyPlain("Paper Fig. 4 - roll-rate DMC (legacy cmpc), unconstrained, [no] {disturbance}", true));
  CHECK_FALSE(IsCertainlyPlain("a,b"));
  for (const char* s : {"a:b", "a #b", ",a", "[a", "a\tb", "a "}) CHECK_FALSE(IsCertainlyPlain(s, true));
}

TEST_CASE("The emitter fast path writes what yaml-cpp writes, random strings", "[scenario][emit]") {
  // Mostly the fast path's own characters, with every YAML indicator and blank mixed in.
  const std::string alphabet =
      "aZ09_.+-/() "
      "aZ09_.+-/() "
      ":#,[]{}?!&*|>'\"%@`~=\t";
  std::mt19937 rng(20261224);
  std::uniform_int_distribution<std::size_t> length(0, 8), pick(0, alphabet.size() - 1);
  int fast = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::string s;
    for (std::size_t n = length(rng); n > 0; --n) s += alphabet[pick(rng)];
    fast += IsCertainlyPlain(s, true);
    RequireSameAsYamlCpp(s);
  }
  CHECK(fast > 250);  // the fast path itself was exercised, not only the fallback
}
