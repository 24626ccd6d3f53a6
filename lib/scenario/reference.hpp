#pragma once
/// The key tables of docs/scenario-reference.md, generated from the scenario schema
/// (docs/scenario-schema.md "The reference tables").
#include <string>
#include <vector>

namespace uavmpc::scenario {

/// The names of the blocks with a generated table: "simulation", "output", "analysis",
/// "controller.dmc", … .
std::vector<std::string> ReferenceBlocks();
/// The Markdown table (| key | meaning | default |) of one block; throws std::invalid_argument for
/// an unknown name.
std::string ReferenceTable(const std::string& block);
/// The text with every region `<!-- schema:NAME -->` … `<!-- /schema -->` replaced by NAME's
/// table (the rest unchanged); throws std::invalid_argument for an unknown NAME or an unclosed
/// region.
std::string UpdateReference(const std::string& markdown);

}  // namespace uavmpc::scenario
