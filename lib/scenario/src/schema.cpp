// The scenario schema's archives and non-template keys (schema.hpp).
#include "schema.hpp"

#include <fmt/format.h>

#include <cmath>

#include "loader_detail.hpp"
#include "scenario/loader.hpp"

namespace uavmpc::scenario::schema {

std::string Suggest(const std::string& name, const std::vector<std::string>& candidates) {
  return detail::SuggestName(name, candidates);
}

bool impl::Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

Node Archive::node() const {
  static const detail::Context none;
  return Node(YAML::Node(YAML::NodeType::Undefined), "", &none, YAML::Mark());
}

// ---------------------------------------------------------------------------------------------
// Archives

void ParseArchive::Run(const Node& node, const Keys& keys, bool any_first) {
  if (any_first) {
    ParseArchive first(node, true);
    keys(first);
  }
  ParseArchive archive(node, false);
  keys(archive);
}

void ParseArchive::Parse(const Node& node, const Keys& keys) {
  KeyCollector names;
  keys(names);
  node.CheckKeys(names.names);
  Run(node, keys, names.any_parse_first);
}

void ParseArchive::ParseKeys(const Node& node, const Keys& keys) {
  KeyCollector names;
  keys(names);
  Run(node, keys, names.any_parse_first);
}

namespace {
/// Records the names of the keys that are written, without calling their closures.
class EmitOrder : public Archive {
 public:
  void Visit(const Key& key) override {
    if (key.emitted && key.emit) names.push_back(key.name);
  }
  std::vector<std::string> names;
};
}  // namespace

void EmitArchive::EmitKeys(YAML::Emitter& e, const Keys& keys, bool sorted) {
  if (!sorted) {  // one pass: EmitAfter keys wait for their anchor (Visit)
    EmitArchive archive(e);
    keys(archive);
    for (const Key& k : archive.pending_) archive.Write(k);  // their anchor was not written
    return;
  }
  EmitOrder order;
  keys(order);
  std::sort(order.names.begin(), order.names.end());
  for (const auto& name : order.names) {
    EmitArchive archive(e, &name);
    keys(archive);
  }
}

void EmitArchive::Write(const Key& key) {
  e_ << YAML::Key << YamlText{key.name} << YAML::Value;
  key.emit(e_);
}

void EmitArchive::Visit(const Key& key) {
  if (!key.emitted || !key.emit || (only_ && key.name != *only_)) return;
  if (!only_ && !key.emit_after.empty()) return pending_.push_back(key);
  Write(key);
  if (only_ || pending_.empty()) return;
  for (std::size_t i = 0; i < pending_.size();) {  // the keys anchored at this one
    if (pending_[i].emit_after != key.name) {
      ++i;
      continue;
    }
    Key anchored = std::move(pending_[i]);
    pending_.erase(pending_.begin() + static_cast<std::ptrdiff_t>(i));
    anchored.emit_after.clear();
    Visit(anchored);  // and the keys anchored at it
    i = 0;            // the list changed
  }
}

void EmitArchive::EmitMap(YAML::Emitter& e, const Keys& keys, bool flow, bool sorted) {
  if (flow) e << YAML::Flow;
  e << YAML::BeginMap;
  EmitKeys(e, keys, sorted);
  e << YAML::EndMap;
}

void DocArchive::Visit(const Key& key) {
  if (!key.documented) return;
  const std::string name = prefix_ + (key.doc_name.empty() ? key.name : key.doc_name);
  if (key.children && !key.has_meaning()) {
    DocArchive child(name + ".");
    key.children(child);
    rows_.insert(rows_.end(), child.rows_.begin(), child.rows_.end());
    return;
  }
  rows_.push_back({name, key.Meaning(), key.required ? "(required)" : key.default_text ? key.default_text() : ""});
}

std::string DocArchive::Markdown() const {
  auto cell = [](const std::string& text) {  // a | inside a cell would end it
    std::string out;
    for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string out = "| key | meaning | default |\n|---|---|---|\n";
  for (const auto& r : rows_) out += "| `" + r.key + "` | " + cell(r.meaning) + " | " + cell(r.default_text) + " |\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Keys

DoubleList::DoubleList(const char* name, std::vector<double>* field) : field_(field) { key_.name = name; }

DoubleList::operator Key() const {
  Key k = key_;
  auto* field = field_;
  const auto check = check_;
  const bool required = k.required;
  k.parse = [=](const Node& n) {
    if (!n.defined()) {
      if (required) n.Fail("is required but missing");
      return;
    }
    *field = n.AsDoubleList();
    if (check) check(n, *field);
  };
  k.emit = [field](YAML::Emitter& e) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double x : *field) e << YamlNum(x);
    e << YAML::EndSeq;
  };
  return k;
}

FixedVector::FixedVector(const char* name, Vector* field, Index size, std::string what)
    : field_(field), size_(size), what_(std::move(what)) {
  key_.name = name;
}

FixedVector::operator Key() const {
  Key k = key_;
  auto* field = field_;
  const Index size = size_;
  const std::string what = what_;
  k.parse = [=](const Node& n) {
    if (!n.defined()) return void(*field = Vector::Zero(size));
    const auto v = n.AsDoubleList();
    if (static_cast<Index>(v.size()) != size)
      n.Fail(fmt::format("must have one entry per {} ({}, got {})", what, size, v.size()));
    *field = Eigen::Map<const Vector>(v.data(), size);
    if (!field->allFinite()) n.FailGot("must be finite");
  };
  k.emit = [field](YAML::Emitter& e) {
    e << YAML::Flow << YAML::BeginSeq;
    for (Index i = 0; i < field->size(); ++i) e << YamlNum((*field)(i));
    e << YAML::EndSeq;
  };
  if (!k.default_text) k.default_text = [] { return "zeros"; };
  return k;
}

SquareMatrix::SquareMatrix(const char* name, Matrix* field, Index size, std::string what)
    : field_(field), size_(size), what_(std::move(what)) {
  key_.name = name;
}

SquareMatrix::operator Key() const {
  Key k = key_;
  auto* field = field_;
  const Index size = size_;
  const std::string what = what_;
  const auto check = check_;
  const bool required = k.required;
  k.parse = [=](const Node& n) {
    if (!n.defined()) {
      if (required) n.Fail("is required but missing");
      return;
    }
    *field = detail::ParseSquareMatrix(n, size, what.c_str());
    if (check) check(n, *field);
  };
  k.emitted = k.emitted && field_->size() > 0;
  k.emit = [field](YAML::Emitter& e) { detail::EmitSquare(e, *field); };
  return k;
}

NameList::NameList(const char* name, std::vector<std::string>* field, std::vector<std::string> known, std::string what)
    : field_(field), known_(std::move(known)), what_(std::move(what)) {
  key_.name = name;
}

NameList::operator Key() const {
  Key k = key_;
  auto* field = field_;
  const auto known = known_;
  const auto what = what_;
  const bool unique = unique_;
  const auto check = check_;
  k.parse = [=](const Node& n) {
    if (!n.defined()) return;
    n.RequireSequence();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string name = n.at(i).AsString();
      if (!impl::Contains(known, name)) n.at(i).Fail("unknown " + what + " '" + name + "'" + Suggest(name, known));
      if (unique && impl::Contains(*field, name)) n.at(i).FailGot("is listed twice");
      field->push_back(name);
    }
    if (check) check(n, *field);
  };
  k.emit = [field](YAML::Emitter& e) {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : *field) e << YamlText{x};
    e << YAML::EndSeq;
  };
  return k;
}

Map::operator Key() const {
  Key k = key_;
  const auto keys = keys_;
  bool* given = given_;
  const auto not_map = not_map_;
  const bool required = k.required;
  k.parse = [=](const Node& n) {
    if (given) {
      *given = n.defined();
      if (!*given) return;
    }
    if (required && !n.defined()) n.Fail("is required but missing");
    if (!not_map.empty() && n.defined() && !n.is_map()) n.FailGot(not_map);
    ParseArchive::Parse(n, keys);
  };
  if (given_ && !*given_) k.emitted = false;
  const bool flow = flow_, sorted = sorted_;
  k.emit = [keys, flow, sorted](YAML::Emitter& e) { EmitArchive::EmitMap(e, keys, flow, sorted); };
  k.children = keys;
  return k;
}

}  // namespace uavmpc::scenario::schema
