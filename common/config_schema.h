#pragma once
/// @file
/// A config's schema written once: a table of fields, each with its key, kind, range,
/// units and a one-line doc, that drives reading YAML, writing YAML, validating an
/// in-memory config, rendering a Markdown settings table and binding Python properties.
///
/// Design. Two layers, so that a schema can be known at compile time (a struct's
/// members) or only at run time (the settings of a registered filter):
///
/// - **FieldSpec** is plain data: key, FieldKind, FieldRange, units, doc. A **FieldValue**
///   (a std::variant) holds one value of any kind. Everything that needs no YAML works
///   on these alone (common/config_schema.cc): CheckFieldValue ("key = value is out of
///   range, expected <range>"), DescribeRange, FormatFieldValue (the value as YAML),
///   WriteYamlFields (commented YAML of a list of specs and values, nested keys as
///   nested maps) and RenderMarkdownTable. A run-time schema is a std::vector<FieldSpec>
///   plus whatever holds its values (e.g. a std::map<std::string, double>).
/// - **Field<Config>** binds a spec to a struct: `get` and `set` convert between the
///   member and a FieldValue. Bind() deduces the kind from the member's type (double,
///   int, std::int64_t, std::uint64_t, bool, std::string, std::vector<int>, or a
///   vector of doubles with size() and operator[], e.g. a fixed-size Eigen vector);
///   BindChoice() binds an enum by name, BindMapEntry() one number of a map member (a
///   run-time schema's values). A FieldTable<Config> (a vector of them) then
///   drives the templates below, and ReadFields() in common/internal/config_schema_yaml.h
///   reads YAML into a config (yaml-cpp stays out of this header).
///
/// Keys. A key is a dotted path for nested maps ("integrator.rtol"); fields of one map
/// must be contiguous in a table (WriteYamlFields refuses otherwise). A default is the
/// value of a default-constructed Config. Cross-field checks (products of sizes,
/// parameter counts) are not part of a spec: they stay explicit functions, run after
/// the per-field checks.
///
/// Ranges. Numbers (and each element of a list or vector) may have a lower and an
/// upper end, each closed or open; NaN is outside any range with an end, and an open
/// end at infinity refuses infinity ("0 <= learning_rate < inf"). Lists have a length
/// range; choices a list of names. Integer bounds are doubles, exact up to 2^53.
///
/// Typical use:
///
///     FieldTable<Run> table = {
///         Bind<Run>({.key = "gamma", .range = FieldRange().AtLeast(0).AtMost(1), .doc = "discount"},
///                   [](auto& r) -> auto& { return r.ppo.gamma; }),
///         Bind<Run>({.key = "iterations", .range = FieldRange().AtLeast(1), .doc = "PPO iterations"},
///                   &Run::iterations),
///         BindChoice<Run>({.key = "activation", .doc = "hidden activation"}, &Run::activation,
///                         {{"tanh", Activation::kTanh}, {"relu", Activation::kRelu}})};

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace safedock::config {

/// The type of a field's value (and the FieldValue alternative that holds it).
enum class FieldKind {
  kDouble,        ///< double
  kInt,           ///< int (held as std::int64_t, checked to fit an int)
  kInt64,         ///< std::int64_t
  kUint64,        ///< std::uint64_t
  kBool,          ///< bool
  kString,        ///< std::string, any text
  kChoice,        ///< one of FieldRange::names (held as the name)
  kDoubleVector,  ///< FieldSpec::size doubles (std::vector<double>)
  kIntList,       ///< a list of ints of any length within FieldRange's counts (std::vector<std::int64_t>)
};

/// One value of any kind: double; int, int64 (std::int64_t); uint64; bool; string and
/// choice (std::string); double vector; int list.
using FieldValue = std::variant<double, std::int64_t, std::uint64_t, bool, std::string, std::vector<double>,
                                std::vector<std::int64_t>>;

/// One end of a numeric range: `value` itself is allowed unless `open`.
struct RangeEnd {
  double value = 0.0;  ///< the bound (in the field's units)
  bool open = false;   ///< true: value itself is excluded
};

/// What a field accepts: a numeric interval (for numbers, and each element of a list or
/// vector), a list of names (choices), a length range (int lists). Built by chaining:
/// FieldRange().AtLeast(0).Below(kInfinity).
struct FieldRange {
  std::optional<RangeEnd> lower{};  ///< none: unbounded below
  std::optional<RangeEnd> upper{};  ///< none: unbounded above
  std::vector<std::string> names{}; ///< kChoice: the allowed names (BindChoice fills them)
  std::size_t min_count = 0;        ///< kIntList: fewest entries
  std::size_t max_count = std::numeric_limits<std::size_t>::max();  ///< kIntList: most entries

  /// value >= x.
  FieldRange& AtLeast(double x) { lower = RangeEnd{x, false}; return *this; }
  /// value > x.
  FieldRange& Above(double x) { lower = RangeEnd{x, true}; return *this; }
  /// value <= x.
  FieldRange& AtMost(double x) { upper = RangeEnd{x, false}; return *this; }
  /// value < x (Below(inf): finite).
  FieldRange& Below(double x) { upper = RangeEnd{x, true}; return *this; }
  /// A list of `fewest` to `most` entries.
  FieldRange& Count(std::size_t fewest, std::size_t most) { min_count = fewest; max_count = most; return *this; }
};

/// +infinity, for open upper ends ("finite").
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One field of a schema, as data (known at compile time or at run time).
struct FieldSpec {
  std::string key{};                    ///< dotted path for nested maps: "gamma", "integrator.rtol"
  FieldKind kind = FieldKind::kDouble;  ///< set by Bind/BindChoice from the member's type
  FieldRange range{};                   ///< what is allowed (empty: anything of the kind)
  std::string units{};                  ///< "s", "rad", "" for none
  std::string doc{};                    ///< one line: what it is, where its default comes from
  std::string items = "entries";        ///< lists: what the entries are, plural ("layer widths"), for messages
  std::size_t size = 0;                 ///< kDoubleVector: its length (Bind takes it from the default)
};

/// The YAML value text of `value` (a `spec.kind` value): "0.9", "1.0e-04", "17", "true",
/// "tanh", "[256, 256]", a string plain if safe else double-quoted.
std::string FormatFieldValue(const FieldSpec& spec, const FieldValue& value);
/// The range as text: "0 <= gamma <= 1", "evaluate_every >= 0", "0 < kl_target < inf",
/// "tanh or relu", "1 to 16 layer widths, each 1 <= hidden <= 4096"; "" if unrestricted.
std::string DescribeRange(const FieldSpec& spec);
/// Nothing if `value` is allowed, else the message: "key = value is out of range,
/// expected <range>", "key has 0 layer widths, expected 1 to 16", "key = 'x' is not a
/// valid key, expected a or b", "key holds a bool, expected a number" (wrong alternative).
std::optional<std::string> CheckFieldValue(const FieldSpec& spec, const FieldValue& value);
/// As CheckFieldValue, for one number (a scalar or one element of a list or vector).
std::optional<std::string> CheckFieldNumber(const FieldSpec& spec, const FieldValue& number);
/// As CheckFieldValue, for a list's length only.
std::optional<std::string> CheckFieldCount(const FieldSpec& spec, std::size_t count);
/// How WriteYamlFields lays its YAML out beyond the fields' own lines.
struct YamlLayout {
  std::map<std::string, std::string> map_comments{};  ///< dotted path of a nested map -> its line's comment
  bool align_comments = true;                         ///< comments in one column, else two spaces after the value
};
/// YAML of `values[i]` under `specs[i].key`, nested keys as nested maps, each line
/// commented with its doc, units and range (a map's line with its `layout` comment);
/// `header` lines (without '#') come first. Throws std::logic_error if the fields of
/// one map are not contiguous.
std::string WriteYamlFields(const std::vector<FieldSpec>& specs, const std::vector<FieldValue>& values,
                            const std::vector<std::string>& header, const YamlLayout& layout = {});
/// A Markdown table | key | default | range | units | meaning |, one row per spec,
/// `defaults[i]` its default; ends with a newline.
std::string RenderMarkdownTable(const std::vector<FieldSpec>& specs, const std::vector<FieldValue>& defaults);

/// A spec bound to a member of Config: `get` reads it as a FieldValue of the spec's
/// kind, `set` writes such a value into it (range checks are the caller's).
template <class Config>
struct Field {
  FieldSpec spec;                                         ///< key, kind, range, units, doc
  std::function<FieldValue(const Config&)> get;           ///< the member as a FieldValue
  std::function<void(Config&, const FieldValue&)> set;    ///< a FieldValue of spec.kind into the member
};

/// A config's schema: its fields in file order.
template <class Config>
using FieldTable = std::vector<Field<Config>>;

namespace internal_schema {

template <class T, class = void>
struct IsDoubleVector : std::false_type {};
template <class T>
struct IsDoubleVector<T, std::void_t<decltype(std::declval<const T&>().size()), decltype(std::declval<T&>()[0])>>
    : std::is_same<std::decay_t<decltype(std::declval<T&>()[0])>, double> {};

// The kind of a member type.
template <class T>
constexpr FieldKind KindOf() {
  if constexpr (std::is_same_v<T, double>) return FieldKind::kDouble;
  else if constexpr (std::is_same_v<T, int>) return FieldKind::kInt;
  else if constexpr (std::is_same_v<T, std::int64_t>) return FieldKind::kInt64;
  else if constexpr (std::is_same_v<T, std::uint64_t>) return FieldKind::kUint64;
  else if constexpr (std::is_same_v<T, bool>) return FieldKind::kBool;
  else if constexpr (std::is_same_v<T, std::string>) return FieldKind::kString;
  else if constexpr (std::is_same_v<T, std::vector<int>>) return FieldKind::kIntList;
  else {
    static_assert(IsDoubleVector<T>::value,
                  "Bind: double, int, int64, uint64, bool, string, vector<int> or a vector of doubles");
    return FieldKind::kDoubleVector;
  }
}

// A member as a FieldValue.
template <class T>
FieldValue ToValue(const T& member) {
  constexpr FieldKind kind = KindOf<T>();
  if constexpr (kind == FieldKind::kInt) return std::int64_t{member};
  else if constexpr (kind == FieldKind::kIntList) return std::vector<std::int64_t>(member.begin(), member.end());
  else if constexpr (kind == FieldKind::kDoubleVector) {
    std::vector<double> out(static_cast<std::size_t>(member.size()));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = member[static_cast<decltype(member.size())>(i)];
    return out;
  } else {
    return member;
  }
}

// A FieldValue (of T's kind) into a member; a vector of another length is refused.
template <class T>
void FromValue(const FieldValue& value, T* member, const std::string& key) {
  constexpr FieldKind kind = KindOf<T>();
  if constexpr (kind == FieldKind::kInt) {
    *member = static_cast<int>(std::get<std::int64_t>(value));
  } else if constexpr (kind == FieldKind::kIntList) {
    const auto& list = std::get<std::vector<std::int64_t>>(value);
    member->assign(list.begin(), list.end());
  } else if constexpr (kind == FieldKind::kDoubleVector) {
    const auto& v = std::get<std::vector<double>>(value);
    if (v.size() != static_cast<std::size_t>(member->size())) {
      throw std::invalid_argument(key + " has " + std::to_string(v.size()) + " entries, expected " +
                                  std::to_string(member->size()));
    }
    for (std::size_t i = 0; i < v.size(); ++i) (*member)[static_cast<decltype(member->size())>(i)] = v[i];
  } else {
    *member = std::get<T>(value);
  }
}

}  // namespace internal_schema

/// A field for the member that `access` reaches: a pointer to member (&Config::x) or a
/// callable taking `auto&` and returning a reference ([](auto& c) -> auto& { return c.a.b; }).
/// The kind comes from the member's type; a vector's size from the default config.
template <class Config, class Access>
Field<Config> Bind(FieldSpec spec, Access access) {
  using T = std::decay_t<decltype(std::invoke(access, std::declval<Config&>()))>;
  spec.kind = internal_schema::KindOf<T>();
  if constexpr (internal_schema::KindOf<T>() == FieldKind::kDoubleVector) {
    const Config defaults{};
    spec.size = static_cast<std::size_t>(std::invoke(access, defaults).size());
  }
  std::string key = spec.key;
  return Field<Config>{std::move(spec),
                       [access](const Config& c) { return internal_schema::ToValue(std::invoke(access, c)); },
                       [access, key](Config& c, const FieldValue& v) {
                         internal_schema::FromValue(v, &std::invoke(access, c), key);
                       }};
}

/// A field for an enum member written by name: `names` pairs each name with its value
/// (the range's names, in that order). Getting a value without a name throws std::logic_error.
template <class Config, class Access, class Enum>
Field<Config> BindChoice(FieldSpec spec, Access access, std::vector<std::pair<std::string, Enum>> names) {
  spec.kind = FieldKind::kChoice;
  spec.range.names.clear();
  for (const auto& entry : names) spec.range.names.push_back(entry.first);
  std::string key = spec.key;
  auto get = [access, names, key](const Config& c) -> FieldValue {
    for (const auto& [name, value] : names) {
      if (std::invoke(access, c) == value) return name;
    }
    throw std::logic_error(key + " holds a value without a name");
  };
  auto set = [access, names, key](Config& c, const FieldValue& v) {
    for (const auto& [name, value] : names) {
      if (std::get<std::string>(v) == name) {
        std::invoke(access, c) = value;
        return;
      }
    }
    throw std::invalid_argument(key + " = '" + std::get<std::string>(v) + "' is not one of its names");
  };
  return Field<Config>{std::move(spec), std::move(get), std::move(set)};
}

/// A field for the number `name` in a map member that `access` reaches (e.g. a
/// std::map<std::string, double> of a filter's settings, whose specs come at run time):
/// spec.kind becomes kDouble; getting an entry the map lacks throws std::out_of_range.
template <class Config, class Access>
Field<Config> BindMapEntry(FieldSpec spec, Access access, std::string name) {
  spec.kind = FieldKind::kDouble;
  auto get = [access, name](const Config& c) -> FieldValue {
    const auto& map = std::invoke(access, c);
    const auto it = map.find(name);
    if (it == map.end()) throw std::out_of_range("no setting '" + name + "'");
    return double{it->second};
  };
  auto set = [access, name](Config& c, const FieldValue& v) { std::invoke(access, c)[name] = std::get<double>(v); };
  return Field<Config>{std::move(spec), std::move(get), std::move(set)};
}

/// The specs of `table`, in order.
template <class Config>
std::vector<FieldSpec> Specs(const FieldTable<Config>& table) {
  std::vector<FieldSpec> specs;
  for (const Field<Config>& f : table) specs.push_back(f.spec);
  return specs;
}

/// The values of `config`'s fields, in the table's order.
template <class Config>
std::vector<FieldValue> Values(const FieldTable<Config>& table, const Config& config) {
  std::vector<FieldValue> values;
  for (const Field<Config>& f : table) values.push_back(f.get(config));
  return values;
}

/// Runs CheckFieldValue on every field of `config` in order; the first failure calls
/// `fail(key, message)`, which must throw.
template <class Config, class Fail>
void ValidateFields(const FieldTable<Config>& table, const Config& config, const Fail& fail) {
  for (const Field<Config>& f : table) {
    if (const std::optional<std::string> message = CheckFieldValue(f.spec, f.get(config))) fail(f.spec.key, *message);
  }
}

/// `config` as commented YAML (WriteYamlFields) that ReadFields reads back identically.
template <class Config>
std::string FieldsToYaml(const FieldTable<Config>& table, const Config& config,
                         const std::vector<std::string>& header) {
  return WriteYamlFields(Specs(table), Values(table, config), header);
}

/// The Markdown settings table of `table`, defaults from a default-constructed Config.
template <class Config>
std::string FieldsMarkdownTable(const FieldTable<Config>& table) {
  return RenderMarkdownTable(Specs(table), Values(table, Config{}));
}

/// The field of `table` with `key`, or nullptr.
template <class Config>
const Field<Config>* FindField(const FieldTable<Config>& table, const std::string& key) {
  for (const Field<Config>& f : table) {
    if (f.spec.key == key) return &f;
  }
  return nullptr;
}

}  // namespace safedock::config
