#pragma once
/// Internal to lib/scenario: a located, strict view of a yaml-cpp node. Not a public header of
/// the library (yaml-cpp types stay inside lib/scenario).
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace uavmpc::scenario::detail {

struct Context {
  std::string file;
  std::map<std::string, std::string> overrides;  ///< normalised key path → the --set argument
  mutable std::vector<std::string> inputs;       ///< every file the scenario reads (Scenario::input_files)
};

class Node {
 public:
  Node(YAML::Node node, std::string path, const Context* context, YAML::Mark parent_mark)
      : node_(std::move(node)), path_(std::move(path)), context_(context), parent_mark_(parent_mark) {}

  bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsDefined() && node_.IsMap(); }
  bool is_sequence() const { return node_.IsDefined() && node_.IsSequence(); }
  bool is_scalar() const { return node_.IsDefined() && node_.IsScalar(); }
  const std::string& path() const { return path_; }
  const std::string& file() const { return context_->file; }                           ///< the scenario file
  void NoteInput(const std::string& path) const { context_->inputs.push_back(path); }  ///< a file read
  std::size_t size() const { return node_.IsDefined() ? node_.size() : 0; }

  Node operator[](const std::string& key) const;
  Node at(std::size_t index) const;
  std::vector<std::string> keys() const;

  [[noreturn]] void Fail(const std::string& message) const;
  [[noreturn]] void FailGot(const std::string& message) const { Fail(message + " (got " + Got() + ")"); }
  /// Unknown keys are errors with a did-you-mean. Requires a map (or an undefined node).
  void CheckKeys(std::initializer_list<const char*> allowed) const;
  void CheckKeys(const std::vector<std::string>& allowed) const;
  void RequireMap() const;
  void RequireSequence() const;

  std::string Location() const;
  std::string Got() const;

  double AsDouble() const;  ///< finite or ±inf (.inf / inf); NaN rejected
  double AsFinite() const;
  int AsInt() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubleList() const;  ///< a sequence, or a scalar as a one-element list
  std::vector<int> AsIntList() const;
  Matrix AsMatrix() const;  ///< list of rows (list of lists); a scalar is 1×1; [] is 0×0

  double Double(const std::string& key, double fallback) const;
  int Int(const std::string& key, int fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  Node Required(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string path_;
  const Context* context_;
  YAML::Mark parent_mark_;
};

}  // namespace uavmpc::scenario::detail
