#pragma once
/// Internal to lib/scenario: the template definitions of schema.hpp (included at its end).
#include <cstdint>
#include <type_traits>

namespace uavmpc::scenario::schema {
namespace impl {

template <typename T>
T Read(const Node& n, bool allow_inf) {
  if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long>) {
    return n.AsInt();
  } else if constexpr (std::is_same_v<T, double>) {
    return allow_inf ? n.AsDouble() : n.AsFinite();
  } else if constexpr (std::is_same_v<T, bool>) {
    return n.AsBool();
  } else if constexpr (std::is_same_v<T, std::string>) {
    return n.AsString();
  } else {
    static_assert(std::is_same_v<T, std::uint64_t>, "a scalar key is int, double, bool, string or uint64");
    return static_cast<std::uint64_t>(n.AsFinite());
  }
}

inline void Write(YAML::Emitter& e, int v) { e << v; }
inline void Write(YAML::Emitter& e, long v) { e << v; }
inline void Write(YAML::Emitter& e, std::uint64_t v) { e << v; }
inline void Write(YAML::Emitter& e, double v) { e << YamlNum(v); }
inline void Write(YAML::Emitter& e, bool v) { e << v; }
inline void Write(YAML::Emitter& e, const std::string& v) { e << YamlText{v}; }
/// A horizon list: one value as a scalar, several as a flow list.
inline void Write(YAML::Emitter& e, const std::vector<double>& v) {
  if (v.size() == 1) return void(e << YamlNum(v[0]));
  e << YAML::Flow << YAML::BeginSeq;
  for (double x : v) e << YamlNum(x);
  e << YAML::EndSeq;
}

inline std::string Text(int v) { return std::to_string(v); }
inline std::string Text(long v) { return std::to_string(v); }
inline std::string Text(std::uint64_t v) { return std::to_string(v); }
inline std::string Text(double v) { return Num(v); }
inline std::string Text(bool v) { return v ? "true" : "false"; }
inline std::string Text(const std::string& v) { return v.empty() ? "\"\"" : v; }

bool Contains(const std::vector<std::string>& names, const std::string& name);

}  // namespace impl

template <typename T>
Scalar<T>::operator Key() const {
  Key k = this->key_;
  T* field = field_;
  // The checks are copied once, into the closure (a named copy captured by value was a second).
  k.parse = [field, allow_inf = allow_inf_, required = k.required, checks = checks_](const Node& n) {
    if (!n.defined()) {
      if (required) n.Fail("is required but missing");
      return;
    }
    *field = impl::Read<T>(n, allow_inf);
    for (const auto& check : checks) check(n, *field);
  };
  k.emit = [field](YAML::Emitter& e) { impl::Write(e, *field); };
  if (!k.default_text) k.default_text = [field] { return "`" + impl::Text(*field) + "`"; };
  return k;
}

template <typename V>
PerSignal<V>::operator Key() const {
  Key k = this->key_;
  auto* field = field_;
  const auto names = names_;
  const auto read = read_;
  const auto initial = initial_;
  const auto form = form_;
  const auto complete = complete_;
  const bool required = k.required;
  k.parse = [=](const Node& n) {
    if (initial)
      for (const auto& name : names) (*field)[name] = *initial;
    if (!n.defined()) {
      if (required) n.Fail("is required but missing");
      return;
    }
    const bool for_all = n.is_scalar() || (form == PerSignalForm::kNumberOrList && n.is_sequence());
    if (for_all) {
      for (const auto& name : names) (*field)[name] = read(n);
    } else {
      if (form == PerSignalForm::kNumber && !n.is_map()) n.FailGot("must be a number or a map signal -> number");
      for (const auto& key : n.keys())
        if (!impl::Contains(names, key)) n[key].Fail("unknown signal" + Suggest(key, names));
      for (const auto& name : names)
        if (n[name].defined()) (*field)[name] = read(n[name]);
    }
    if (!complete.empty())
      for (const auto& name : names)
        if (!field->count(name)) n.Fail("needs a value for " + complete + " '" + name + "'");
  };
  const bool block = block_;
  k.emit = [field, block](YAML::Emitter& e) {
    if (!block) e << YAML::Flow;
    e << YAML::BeginMap;
    for (const auto& [name, v] : *field) {
      e << YAML::Key << YamlText{name} << YAML::Value;
      if constexpr (std::is_same_v<V, int>)
        e << YamlNum(static_cast<double>(v));
      else
        impl::Write(e, v);
    }
    e << YAML::EndMap;
  };
  return k;
}

template <typename V>
NamedMaps<V>::operator Key() const {
  Key k = this->key_;
  auto* field = field_;
  const auto names = names_;
  const auto keys = keys_;
  const auto unknown = unknown_, not_map = not_map_, entry_not_map = entry_not_map_;
  const bool every_name = every_name_;
  const auto check = check_;
  k.parse = [=](const Node& n) {
    if (every_name)
      for (const auto& name : names) (*field)[name] = V{};
    if (!n.defined()) return;
    if (!n.is_map()) {
      if (not_map.empty()) n.RequireMap();
      n.FailGot(not_map);
    }
    for (const auto& key : n.keys()) {
      const Node v = n[key];
      if (!impl::Contains(names, key)) v.Fail(unknown + Suggest(key, names));
      if (!entry_not_map.empty() && !v.is_map()) v.FailGot(entry_not_map);
      V entry = every_name ? (*field)[key] : V{};
      ParseArchive::Parse(v, [&](Archive& b) { keys(b, entry, key); });
      if (check) check(v, entry, key);
      (*field)[key] = entry;
    }
  };
  if (omit_empty_ && field_->empty()) k.emitted = false;
  k.emit = [field, keys](YAML::Emitter& e) {
    e << YAML::BeginMap;
    for (auto& [name, entry] : *field) {
      e << YAML::Key << YamlText{name} << YAML::Value;
      auto& value = entry;
      const auto& key = name;
      EmitArchive::EmitMap(
          e, [&](Archive& b) { keys(b, value, key); }, true);
    }
    e << YAML::EndMap;
  };
  if (!doc_entries_.empty()) {
    const auto entries = doc_entries_;
    const std::string name = k.name;
    k.children = [entries, keys, name](Archive& a) {
      for (const auto& [label, role] : entries) {
        Key entry;
        entry.name = label;
        entry.children = [&keys, role = role](Archive& b) {
          V v{};
          keys(b, v, role);
        };
        a.Visit(entry);
      }
    };
  }
  return k;
}

template <typename V>
ListOfMaps<V>::operator Key() const {
  Key k = this->key_;
  auto* field = field_;
  const auto keys = keys_;
  const auto item_not_map = item_not_map_;
  const auto check = check_;
  const bool required = k.required;
  k.parse = [=](const Node& n) {
    if (!n.defined()) {
      if (required) n.Fail("is required but missing");
      return;
    }
    n.RequireSequence();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const Node item = n.at(i);
      if (!item.is_map()) item.FailGot(item_not_map.empty() ? "must be a map" : item_not_map);
      V v{};
      ParseArchive::Parse(item, [&](Archive& b) { keys(b, v); });
      if (check) check(item, v, i);
      field->push_back(std::move(v));
    }
  };
  const bool flow = item_flow_;
  k.emit = [field, keys, flow](YAML::Emitter& e) {
    e << YAML::BeginSeq;
    for (auto& item : *field)
      EmitArchive::EmitMap(
          e, [&](Archive& b) { keys(b, item); }, flow);
    e << YAML::EndSeq;
  };
  k.children = [keys](Archive& a) {
    V v{};
    keys(a, v);
  };
  return k;
}

}  // namespace uavmpc::scenario::schema
