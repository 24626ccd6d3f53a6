// scenario_reference --update FILE | --check FILE: writes (or checks) the generated key tables of
// docs/scenario-reference.md from the scenario schema (docs/scenario-schema.md).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "scenario/reference.hpp"

int main(int argc, char** argv) {
  const std::string mode = argc == 3 ? argv[1] : "";
  if (mode != "--update" && mode != "--check") {
    std::cerr << "usage: scenario_reference --update FILE | --check FILE\n";
    return 2;
  }
  const std::string path = argv[2];
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << "error: cannot open " << path << "\n";
    return 2;
  }
  std::stringstream text;
  text << in.rdbuf();
  std::string updated;
  try {
    updated = uavmpc::scenario::UpdateReference(text.str());
  } catch (const std::exception& e) {
    std::cerr << "error: " << path << ": " << e.what() << "\n";
    return 2;
  }
  if (mode == "--check") {
    if (updated == text.str()) return 0;
    std::cerr << path << " is out of sync with the scenario schema; run: scenario_reference --update " << path << "\n";
    return 1;
  }
  if (updated != text.str()) std::ofstream(path, std::ios::binary) << updated;
  return 0;
}
