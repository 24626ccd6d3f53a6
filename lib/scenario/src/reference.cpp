// The reference tables from the schema (reference.hpp).
#include "scenario/reference.hpp"

#include <functional>
#include <stdexcept>
#include <utility>
#include <variant>

#include "controllers/context.hpp"
#include "flight_mission_schema.hpp"
#include "schema_blocks.hpp"

namespace uavmpc::scenario {
namespace {
using schema::Archive;
using Block = std::pair<std::string, std::function<void(Archive&)>>;

/// A node outside any parse (undefined): the context of the documentation archive.
detail::Node NoNode() { return detail::Node(YAML::Node(), "", schema::root_context(), YAML::Mark()); }

template <typename Spec>
Block Controller() {
  return {std::string("controller.") + Spec::kType, [](Archive& a) {
            static const Scenario none;
            Spec spec;
            a.Visit(schema::ControllerTypeKey(Spec::kType));
            Serialize(a, spec, MakeControllerContext(none, NoNode()));
            if (std::string_view(Spec::kType) != PidSpec::kType) a.Visit(schema::DesignModelKey(none));
          }};
}

/// controller.<type> for every alternative of the registry (controller_spec.hpp), in its order.
template <std::size_t... I>
std::vector<Block> ControllerBlocks(std::index_sequence<I...>) {
  return {Controller<std::variant_alternative_t<I, ControllerSpec>>()...};
}

/// Every block with a generated table, and how to visit its keys with its defaults.
const std::vector<Block>& Blocks() {
  static const std::vector<Block> blocks = [] {
    std::vector<Block> b = {
        {"top-level",
         [](Archive& a) {
           static Scenario none;
           schema::SerializeScenario(a, none);
         }},
        {"plant",
         [](Archive& a) {
           PlantSpec p;
           schema::Serialize(a, p);
         }},
        {"disturbances",
         [](Archive& a) {
           static const Scenario none;
           DisturbanceSpec d;
           schema::Serialize(a, d, none, nullptr);
         }},
        {"simulation",
         [](Archive& a) {
           SimulationSpec s;
           schema::Serialize(a, s);
         }},
        {"estimator",
         [](Archive& a) {
           static const Scenario none;
           EstimatorSpec est;
           schema::Serialize(a, est, none);
         }},
        {"actuators",
         [](Archive& a) {
           static const Scenario none;
           ActuatorSpec act;
           schema::Serialize(a, act, "", none);
         }},
        {"sensors",
         [](Archive& a) {
           SensorSpec sn;
           schema::Serialize(a, sn);
         }},
        {"turbulence",
         [](Archive& a) {
           static const Scenario none;
           TurbulenceSpec t;
           schema::Serialize(a, t, none);
         }},
        {"faults",
         [](Archive& a) {
           static const Scenario none;
           FaultSpec f;
           schema::Serialize(a, f, "", none);
         }},
        {"output",
         [](Archive& a) {
           OutputSpec o;
           schema::Serialize(a, o, {});
         }},
        {"analysis",
         [](Archive& a) {
           AnalysisSpec an;
           schema::Serialize(a, an, {});
         }},
        {"mission",
         [](Archive& a) {
           FlightMissionSpec m;
           schema::Serialize(a, m, {});
         }},
        {"guidance",
         [](Archive& a) {
           GuidanceSpec g;
           schema::Serialize(a, g);
         }},
    };
    for (auto& c : ControllerBlocks(std::make_index_sequence<std::variant_size_v<ControllerSpec>>()))
      b.push_back(std::move(c));
    for (auto& [name, keys] : schema::SignalTypeBlocks()) b.emplace_back(name, keys);
    return b;
  }();
  return blocks;
}
}  // namespace

std::vector<std::string> ReferenceBlocks() {
  std::vector<std::string> names;
  for (const auto& [name, keys] : Blocks()) names.push_back(name);
  return names;
}

std::string ReferenceTable(const std::string& block) {
  for (const auto& [name, keys] : Blocks()) {
    if (name != block) continue;
    schema::DocArchive doc;
    keys(doc);
    return doc.Markdown();
  }
  throw std::invalid_argument("no schema block '" + block + "'");
}

std::string UpdateReference(const std::string& markdown) {
  static const std::string kOpen = "<!-- schema:", kClose = "<!-- /schema -->";
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const auto open = markdown.find(kOpen, pos);
    if (open == std::string::npos) break;
    const auto name_end = markdown.find(" -->", open);
    const auto close = markdown.find(kClose, open);
    if (name_end == std::string::npos || close == std::string::npos)
      throw std::invalid_argument("an unclosed schema region at offset " + std::to_string(open));
    const std::string name = markdown.substr(open + kOpen.size(), name_end - open - kOpen.size());
    const auto body = name_end + 4;
    out += markdown.substr(pos, body - pos) + "\n" + ReferenceTable(name) + kClose;
    pos = close + kClose.size();
  }
  return out + markdown.substr(pos);
}

}  // namespace uavmpc::scenario
