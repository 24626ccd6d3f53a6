#pragma once
/// Internal to lib/scenario: the declarative scenario schema (docs/scenario-schema.md).
///
/// Each block of the scenario is described once, by a function `Serialize(Archive&, Spec&, …)`
/// that visits its keys in order (the pattern of Drake's `Serialize(Archive*)` / `DRAKE_NVP`). A
/// key carries its name, the field it fills, its validators, its default and its documentation;
/// the archives visit the same function:
///   ParseArchive  checks unknown keys (with a did-you-mean), then reads and validates each key;
///                 an absent key keeps the field's default (the struct's initialiser);
///   EmitArchive   writes the block for `--print-config`, every default filled in;
///   DocArchive    collects the rows of the block's reference table (docs/scenario-reference.md);
///   KeyCollector  collects the key names (ParseArchive's unknown-key check).
/// Cross-field checks stay explicit code after the per-key parse, guarded by `a.parsing()` and
/// located with `a.node()[key]`.
///
///   void Serialize(Archive& a, QpSpec& qp) {
///     a.Visit(Int("max_iterations", &qp.max_iterations).AtLeast(1, "must be >= 1")
///                 .Doc("active-set iterations per solve"));
///     a.Visit(Double("tolerance", &qp.tolerance).Positive("must be > 0").Doc("primal feasibility tolerance"));
///     a.Visit(Choice("fallback", &qp.fallback, {{"hold", kHold}, {"clip", kClip}}, "must be 'hold' or 'clip'"));
///   }
///   a.Visit(Map("qp", [&](Archive& b) { Serialize(b, spec.qp); }));   // a nested block
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "yaml_emit.hpp"
#include "yaml_node.hpp"

namespace uavmpc::scenario::schema {

using detail::Node;
class Archive;
using Keys = std::function<void(Archive&)>;

/// One key of a block, type-erased: what each archive does with it. Built by the typed builders
/// below (Int, Double, …, Map, NamedMaps, ListOfMaps, Custom).
struct Key {
  std::string name;
  std::function<void(const Node&)> parse;     ///< the key's node (undefined when absent)
  std::function<void(YAML::Emitter&)> emit;   ///< writes the value (the archive writes the key)
  std::function<std::string()> default_text;  ///< the reference table's default column
  Keys children;                              ///< a nested block: its keys, for the reference table
  std::string meaning;                        ///< the reference table's meaning column (with units)
  /// The same given as a string literal (static storage): kept as the pointer, because every
  /// parse and every --print-config builds every key again, and the text is read only by the
  /// reference table (a copy of each meaning was 4 % of a sweep point).
  const char* meaning_literal = nullptr;
  std::string Meaning() const { return meaning_literal != nullptr ? std::string(meaning_literal) : meaning; }
  bool has_meaning() const { return meaning_literal != nullptr || !meaning.empty(); }
  std::string doc_name;                     ///< its name in the reference table (default: name)
  std::function<void(const Node&)> before;  ///< before the parse: checks on other keys' values
  std::function<void(const Node&)> then;    ///< after the parse: checks on the stored value
  std::string emit_after;                   ///< --print-config writes it right after this key of its block
  bool required = false;
  bool parse_first = false;  ///< parsed in a first pass, before the block's other keys
  bool emitted = true;       ///< false: --print-config leaves it out
  bool documented = true;    ///< false: no row in the reference table
};

/// The visitor of a block's keys.
class Archive {
 public:
  virtual ~Archive() = default;
  virtual void Visit(const Key& key) = 0;
  /// The block's node while parsing (for cross-field checks located at a key); undefined otherwise.
  virtual Node node() const;
  virtual bool parsing() const { return false; }
};

// ---------------------------------------------------------------------------------------------
// Typed keys. Each reads like the loader always has and fails with the message given (FailGot
// appends "(got X)"); the checks run on given values only (the defaults are valid).

using detail::Num;  ///< --print-config's number text: shortest round trip, ±inf as .inf (yaml_emit.hpp)
using detail::YamlNum;
using detail::YamlText;

/// The common options of every builder.
template <typename Self>
class KeyBuilder {
 public:
  Self& Required() { return key_.required = true, self(); }
  /// A literal (static storage: see Key::meaning_literal), or a composed text.
  Self& Doc(const char* meaning) { return key_.meaning.clear(), key_.meaning_literal = meaning, self(); }
  Self& Doc(std::string meaning) { return key_.meaning_literal = nullptr, key_.meaning = std::move(meaning), self(); }
  Self& DefaultText(const char* text) {  // a literal: the closure holds the pointer only
    key_.default_text = [text] { return std::string(text); };
    return self();
  }
  Self& DefaultText(std::string text) {
    key_.default_text = [text] { return text; };
    return self();
  }
  Self& DocAs(std::string name) { return key_.doc_name = std::move(name), self(); }
  Self& EmitIf(bool yes) { return key_.emitted = yes, self(); }
  /// --print-config writes it right after `key`, a key declared later in the same block (the reference
  /// table keeps the declared order).
  Self& EmitAfter(std::string key) { return key_.emit_after = std::move(key), self(); }
  Self& Undocumented() { return key_.documented = false, self(); }
  /// Parsed before the block's other keys (a key whose value their checks need); its place in
  /// the unknown-key list, --print-config and the reference stays where it is declared. The
  /// block's Serialize then runs twice while parsing: the first pass parses only such keys.
  Self& ParseFirst() { return key_.parse_first = true, self(); }
  /// Runs after the key is parsed (given or not), with its node: a check on the stored value.
  Self& Then(std::function<void(const Node&)> check) { return key_.then = std::move(check), self(); }
  /// Runs before the key is parsed (given or not), with its node: e.g. "is only used with …".
  Self& Before(std::function<void(const Node&)> check) { return key_.before = std::move(check), self(); }

 protected:
  Self& self() { return static_cast<Self&>(*this); }
  Key key_;
};

/// A scalar key: int, double, bool, std::string or std::uint64_t (the seed).
template <typename T>
class Scalar : public KeyBuilder<Scalar<T>> {
 public:
  Scalar(const char* name, T* field) : field_(field) { this->key_.name = name; }
  /// double: ±inf allowed (the default reads a finite number).
  Scalar& AllowInf() { return allow_inf_ = true, *this; }
  /// Fails with FailGot(message) unless ok(value).
  Scalar& Check(std::function<bool(const T&)> ok, std::string message) {
    checks_.push_back([ok, message](const Node& n, const T& v) {
      if (!ok(v)) n.FailGot(message);
    });
    return *this;
  }
  /// A check that words its own message: call n.Fail or n.FailGot.
  Scalar& Check(std::function<void(const Node&, const T&)> check) { return checks_.push_back(std::move(check)), *this; }
  Scalar& AtLeast(T min, std::string message) {
    return Check([min](const T& v) { return v >= min; }, std::move(message));
  }
  Scalar& AtMost(T max, std::string message) {
    return Check([max](const T& v) { return v <= max; }, std::move(message));
  }
  Scalar& Positive(std::string message) {
    return Check([](const T& v) { return v > 0; }, std::move(message));
  }
  /// A string from a fixed set.
  Scalar& OneOf(std::vector<T> allowed, std::string message) {
    return Check([allowed](const T& v) { return std::find(allowed.begin(), allowed.end(), v) != allowed.end(); },
                 std::move(message));
  }
  operator Key() const;  // NOLINT(google-explicit-constructor): a builder is visited as its Key

 private:
  T* field_;
  bool allow_inf_ = false;
  std::vector<std::function<void(const Node&, const T&)>> checks_;
};

using Int = Scalar<int>;
using Double = Scalar<double>;
using Bool = Scalar<bool>;
using String = Scalar<std::string>;

/// A string naming one value of E: Choice("fallback", &f, {{"hold", kHold}, {"clip", kClip}}, msg).
template <typename E>
class Choice : public KeyBuilder<Choice<E>> {
 public:
  Choice(const char* name, E* field, std::vector<std::pair<std::string, E>> names, std::string message)
      : field_(field), names_(std::move(names)), message_(std::move(message)) {
    this->key_.name = name;
  }
  operator Key() const {  // NOLINT(google-explicit-constructor)
    Key k = this->key_;
    auto* field = field_;
    const auto names = names_;
    const auto message = message_;
    k.parse = [=](const Node& n) {
      if (!n.defined()) return;
      const std::string v = n.AsString();
      for (const auto& [text, value] : names)
        if (text == v) return void(*field = value);
      n.FailGot(message);
    };
    auto text = [=] {
      for (const auto& [t, value] : names)
        if (value == *field) return t;
      return std::string("?");
    };
    k.emit = [text](YAML::Emitter& e) { e << YamlText{text()}; };
    if (!k.default_text) k.default_text = [text] { return "`" + text() + "`"; };
    return k;
  }

 private:
  E* field_;
  std::vector<std::pair<std::string, E>> names_;
  std::string message_;
};

/// A key whose reading and writing is its own code (its name is still declared only here).
class Custom : public KeyBuilder<Custom> {
 public:
  Custom(const char* name, std::function<void(const Node&)> parse, std::function<void(YAML::Emitter&)> emit) {
    key_.name = name;
    key_.parse = std::move(parse);
    key_.emit = std::move(emit);
  }
  operator Key() const { return key_; }  // NOLINT(google-explicit-constructor)
};

/// A list of numbers (a sequence, or one number as a one-element list), emitted in flow style.
class DoubleList : public KeyBuilder<DoubleList> {
 public:
  DoubleList(const char* name, std::vector<double>* field);
  /// Runs after the list is read: check the values (n is the list's node).
  DoubleList& Check(std::function<void(const Node&, const std::vector<double>&)> check) {
    return check_ = std::move(check), *this;
  }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  std::vector<double>* field_;
  std::function<void(const Node&, const std::vector<double>&)> check_;
};

/// A vector of `size` finite numbers, one per state or input ("must have one entry per <what>
/// (n, got m)"); absent: zeros. Emitted as a flow list.
class FixedVector : public KeyBuilder<FixedVector> {
 public:
  FixedVector(const char* name, Vector* field, Index size, std::string what);
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  Vector* field_;
  Index size_;
  std::string what_;
};

/// A weight-like n×n matrix: a number (·I), a diagonal list or a list of rows; finite, symmetric,
/// positive semidefinite; `what` names it in errors. Emitted as its diagonal when diagonal; an
/// empty matrix is left out.
class SquareMatrix : public KeyBuilder<SquareMatrix> {
 public:
  SquareMatrix(const char* name, Matrix* field, Index size, std::string what);
  /// Runs after the matrix is read (e.g. positive definite).
  SquareMatrix& Check(std::function<void(const Node&, const Matrix&)> check) {
    return check_ = std::move(check), *this;
  }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  Matrix* field_;
  Index size_;
  std::string what_;
  std::function<void(const Node&, const Matrix&)> check_;
};

/// Names from a known set ("unknown <what> 'x'" with a did-you-mean), each at most once when
/// unique ("is listed twice"); emitted as a flow list.
class NameList : public KeyBuilder<NameList> {
 public:
  NameList(const char* name, std::vector<std::string>* field, std::vector<std::string> known, std::string what);
  NameList& Unique() { return unique_ = true, *this; }
  /// After the parse (e.g. "must name at least one output"); n is the list's node.
  NameList& Check(std::function<void(const Node&, const std::vector<std::string>&)> check) {
    return check_ = std::move(check), *this;
  }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  std::vector<std::string>* field_;
  std::vector<std::string> known_;
  std::string what_;
  bool unique_ = false;
  std::function<void(const Node&, const std::vector<std::string>&)> check_;
};

/// How a per-signal value may be written for every signal at once.
enum class PerSignalForm {
  kNumber,        ///< a number for every signal, or a map ("must be a number or a map signal -> number")
  kNumberOrList,  ///< a number or a list for every signal, or a map (horizon lists)
};

/// A per-signal value: one value for every name, or a map name → value (unknown names are errors:
/// "unknown signal" with a did-you-mean). Every name gets Initial(v) first; `read` reads and
/// checks one value at its node. Emitted as a flow map (Block(): a block map).
template <typename V>
class PerSignal : public KeyBuilder<PerSignal<V>> {
 public:
  PerSignal(const char* name, std::map<std::string, V>* field, std::vector<std::string> names,
            std::function<V(const Node&)> read)
      : field_(field), names_(std::move(names)), read_(std::move(read)) {
    this->key_.name = name;
  }
  PerSignal& Initial(V value) {
    initial_ = std::make_shared<V>(value);
    if (!this->key_.default_text) this->key_.default_text = [value] { return "`" + Text(value) + "`"; };
    return *this;
  }
  PerSignal& Form(PerSignalForm form) { return form_ = form, *this; }
  /// After the parse: every name must have a value ("needs a value for <what> 'x'").
  PerSignal& Complete(std::string what) { return complete_ = std::move(what), *this; }
  PerSignal& Block() { return block_ = true, *this; }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  static std::string Text(double v) { return Num(v); }
  static std::string Text(int v) { return std::to_string(v); }
  static std::string Text(const std::vector<double>& v) { return v.size() == 1 ? Num(v[0]) : "[…]"; }
  std::map<std::string, V>* field_;
  std::vector<std::string> names_;
  std::function<V(const Node&)> read_;
  std::shared_ptr<V> initial_;
  PerSignalForm form_ = PerSignalForm::kNumber;
  std::string complete_;
  bool block_ = false;
};

/// A nested map `name: {…}` whose keys `keys` declares.
class Map : public KeyBuilder<Map> {
 public:
  Map(const char* name, Keys keys) : keys_(std::move(keys)) { key_.name = name; }
  Map& Flow() { return flow_ = true, *this; }
  /// --print-config writes its keys sorted by name (the unknown-key message lists the declared order).
  Map& EmitSorted() { return sorted_ = true, *this; }
  /// An optional block: *given tells whether it is there; absent, nothing below it is read.
  Map& Optional(bool* given) { return given_ = given, *this; }
  /// Given but not a map: this message (FailGot; default "must be a map of keys").
  Map& NotMap(std::string message) { return not_map_ = std::move(message), *this; }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  Keys keys_;
  bool flow_ = false, sorted_ = false;
  bool* given_ = nullptr;
  std::string not_map_;
};

/// A map name → settings block (constraints, actuators, sensors, turbulence coupling): each key
/// must be one of `names` (else Unknown(text) + a did-you-mean); each entry is a block whose keys
/// `keys(archive, entry, name)` declares (in the reference table under DocAs, e.g.
/// "constraints.<input>"); Check(…) runs after each entry.
template <typename V>
class NamedMaps : public KeyBuilder<NamedMaps<V>> {
 public:
  using EntryKeys = std::function<void(Archive&, V&, const std::string&)>;
  NamedMaps(const char* name, std::map<std::string, V>* field, std::vector<std::string> names, EntryKeys keys)
      : field_(field), names_(std::move(names)), keys_(std::move(keys)) {
    this->key_.name = name;
  }
  NamedMaps& Unknown(std::string text) { return unknown_ = std::move(text), *this; }
  NamedMaps& NotMap(std::string message) { return not_map_ = std::move(message), *this; }
  NamedMaps& EntryNotMap(std::string message) { return entry_not_map_ = std::move(message), *this; }
  /// Every name present afterwards (default settings), in --print-config too.
  NamedMaps& EveryName() { return every_name_ = true, *this; }
  /// Left out of --print-config when empty.
  NamedMaps& OmitEmpty() { return omit_empty_ = true, *this; }
  NamedMaps& Check(std::function<void(const Node&, V&, const std::string&)> check) {
    return check_ = std::move(check), *this;
  }
  /// The table rows of an entry, e.g. {"<input>", "<output>"} with a representative name each.
  NamedMaps& DocEntries(std::vector<std::pair<std::string, std::string>> entries) {
    return doc_entries_ = std::move(entries), *this;
  }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  std::map<std::string, V>* field_;
  std::vector<std::string> names_;
  EntryKeys keys_;
  std::string unknown_, not_map_, entry_not_map_;
  bool every_name_ = false, omit_empty_ = false;
  std::function<void(const Node&, V&, const std::string&)> check_;
  std::vector<std::pair<std::string, std::string>> doc_entries_;
};

/// A list of maps (disturbances, plant signals): each item a block whose keys `keys` declares;
/// Check(…) runs after each item.
template <typename V>
class ListOfMaps : public KeyBuilder<ListOfMaps<V>> {
 public:
  ListOfMaps(const char* name, std::vector<V>* field, std::function<void(Archive&, V&)> keys)
      : field_(field), keys_(std::move(keys)) {
    this->key_.name = name;
  }
  /// An item is not a map: this message (FailGot).
  ListOfMaps& ItemNotMap(std::string message) { return item_not_map_ = std::move(message), *this; }
  ListOfMaps& ItemFlow() { return item_flow_ = true, *this; }
  ListOfMaps& Check(std::function<void(const Node&, V&, std::size_t)> check) {
    return check_ = std::move(check), *this;
  }
  operator Key() const;  // NOLINT(google-explicit-constructor)

 private:
  std::vector<V>* field_;
  std::function<void(Archive&, V&)> keys_;
  std::string item_not_map_;
  bool item_flow_ = false;
  std::function<void(const Node&, V&, std::size_t)> check_;
};

// ---------------------------------------------------------------------------------------------
// The archives.

/// Reads a block: unknown keys first (a did-you-mean from the declared keys), then each key in
/// the declared order.
class ParseArchive : public Archive {
 public:
  /// Checks node's keys against those `keys` declares, then parses them.
  static void Parse(const Node& node, const Keys& keys);
  /// Parses the keys `keys` declares without the unknown-key check (keys of a block whose other
  /// keys are read elsewhere).
  static void ParseKeys(const Node& node, const Keys& keys);
  void Visit(const Key& key) override {
    if (key.parse_first != first_pass_) return;
    const Node n = node_[key.name];
    if (key.before) key.before(n);
    key.parse(n);
    if (key.then) key.then(n);
  }
  Node node() const override { return node_; }
  bool parsing() const override { return true; }

 private:
  ParseArchive(Node node, bool first_pass) : node_(std::move(node)), first_pass_(first_pass) {}
  static void Run(const Node& node, const Keys& keys, bool any_first);
  Node node_;
  bool first_pass_;  ///< parse only the ParseFirst keys (else only the others)
};

/// Writes a block for --print-config. Each key is written while its Serialize runs (the keys'
/// closures may refer to that function's locals); an EmitAfter key waits for its anchor. A sorted
/// block (Map::EmitSorted) is visited once per key, writing that key only, by name (EmitAfter does
/// not apply there).
class EmitArchive : public Archive {
 public:
  void Visit(const Key& key) override;
  /// Writes the map {…} of the keys `keys` declares (flow: in flow style; sorted: by key name).
  static void EmitMap(YAML::Emitter& e, const Keys& keys, bool flow, bool sorted = false);
  /// Writes the keys `keys` declares into the map the caller has begun.
  static void EmitKeys(YAML::Emitter& e, const Keys& keys, bool sorted = false);

 private:
  explicit EmitArchive(YAML::Emitter& e, const std::string* only = nullptr) : e_(e), only_(only) {}
  void Write(const Key& key);
  YAML::Emitter& e_;
  const std::string* only_;  ///< write only this key (nullptr: every key)
  /// EmitAfter keys waiting for their anchor (a key declared later in the block), written right after
  /// it; those whose anchor is not written come last. They are written within the block's Serialize
  /// call, so their closures may still refer to its locals.
  std::vector<Key> pending_;
};

/// One row of a reference table.
struct DocRow {
  std::string key, meaning, default_text;
};

/// Collects the rows of a block's reference table; nested blocks give name.key rows.
class DocArchive : public Archive {
 public:
  explicit DocArchive(std::string prefix = "") : prefix_(std::move(prefix)) {}
  void Visit(const Key& key) override;
  const std::vector<DocRow>& rows() const { return rows_; }
  /// The rows as a Markdown table: | key | meaning | default |.
  std::string Markdown() const;

 private:
  std::string prefix_;
  std::vector<DocRow> rows_;
};

/// Collects the names of a block's keys (for ParseArchive's unknown-key check).
class KeyCollector : public Archive {
 public:
  void Visit(const Key& key) override {
    names.push_back(key.name);
    any_parse_first = any_parse_first || key.parse_first;
  }
  std::vector<std::string> names;
  bool any_parse_first = false;
};

/// "; did you mean 'x'?" or "; known: a b c".
std::string Suggest(const std::string& name, const std::vector<std::string>& candidates);

/// A String check: the value is one of names, else "unknown <what> 'v'" with Suggest's hint.
inline std::function<void(const Node&, const std::string&)> NameIn(std::vector<std::string> names, std::string what) {
  return [names = std::move(names), what = std::move(what)](const Node& n, const std::string& v) {
    if (std::find(names.begin(), names.end(), v) == names.end())
      n.Fail("unknown " + what + " '" + v + "'" + Suggest(v, names));
  };
}

}  // namespace uavmpc::scenario::schema

#include "schema_impl.hpp"  // the templates' definitions
