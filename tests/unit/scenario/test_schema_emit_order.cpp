// The schema's writing order (lib/scenario/src/schema.cpp, EmitArchive): a block is written in one
// pass in the declared order, an EmitAfter key right after its anchor (declared later), at the end
// when the anchor is not written, and chains of them in order; a sorted block by key name.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "scenario/src/schema.hpp"

namespace schema = uavmpc::scenario::schema;

namespace schema_emit_order_test {

/// A block of integer keys, named and ordered as given; "name>anchor" declares EmitAfter(anchor),
/// "name-" one that is not written.
std::string Written(const std::vector<std::string>& keys, bool sorted = false) {
  std::vector<int> values(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) values[i] = static_cast<int>(i);
  std::vector<std::string> names(keys.size());
  YAML::Emitter e;
  schema::EmitArchive::EmitMap(
      e,
      [&](schema::Archive& a) {
        for (std::size_t i = 0; i < keys.size(); ++i) {
          const std::string& k = keys[i];
          const auto gt = k.find('>');
          names[i] = k.substr(0, std::min(gt, k.find('-')));
          auto key = schema::Int(names[i].c_str(), &values[i]).EmitIf(k.back() != '-');
          if (gt != std::string::npos) key.EmitAfter(k.substr(gt + 1));
          a.Visit(key);
        }
      },
      true, sorted);
  return e.c_str();
}

}  // namespace schema_emit_order_test

using schema_emit_order_test::Written;

TEST_CASE("A block is written in its declared order", "[scenario][schema]") {
  CHECK(Written({"a", "b", "c"}) == "{a: 0, b: 1, c: 2}");
  CHECK(Written({"a", "b-", "c"}) == "{a: 0, c: 2}");
}

TEST_CASE("An EmitAfter key follows its anchor, or comes last without one", "[scenario][schema]") {
  CHECK(Written({"type>time", "time", "value"}) == "{time: 1, type: 0, value: 2}");
  CHECK(Written({"a", "b>c", "c", "d"}) == "{a: 0, c: 2, b: 1, d: 3}");
  // A chain: e after b, b after c.
  CHECK(Written({"a", "b>c", "e>b", "c", "d"}) == "{a: 0, c: 3, b: 1, e: 2, d: 4}");
  // Two keys after the same anchor keep their declared order.
  CHECK(Written({"x>c", "y>c", "c"}) == "{c: 2, x: 0, y: 1}");
  // The anchor is not written, or not declared: the key comes last.
  CHECK(Written({"a", "b>c", "c-", "d"}) == "{a: 0, d: 3, b: 1}");
  CHECK(Written({"b>zz", "a"}) == "{a: 1, b: 0}");
}

TEST_CASE("A sorted block is written by key name", "[scenario][schema]") {
  CHECK(Written({"c", "a", "b"}, true) == "{a: 1, b: 2, c: 0}");
}
