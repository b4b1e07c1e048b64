#pragma once
/// @file
/// YamlDocument, YamlValue and YamlMapReader: the one way safedock reads its YAML
/// files (scenarios, scenes, reference files, training configs), with messages
/// "source:line: key ...: what was wrong, expected what".
///
/// Private to the library: the interface uses yaml-cpp's YAML::Node, so this header
/// is not installed (cmake/SafedockInstall.cmake skips `internal/` folders) and only
/// `.cc` files include it.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

namespace safedock::internal {

class YamlMapReader;

/// Whether a number may be infinite or NaN (YAML's .inf, -.inf, .nan).
enum class Finiteness {
  kAnyDouble,  ///< any double, .inf and .nan included (range checks come later)
  kFinite      ///< a finite double; anything else is an error at its line
};

/// One YAML text being read: its name in messages (a file name), what its root is
/// called ("the scenario"), and the line of every key read so far, so that checks
/// made after reading can still name a line. Not copyable: readers point to it.
class YamlDocument {
 public:
  /// `source` names the text in messages; `root_name` names the root map when it is
  /// wrong as a whole ("the scenario is a sequence, expected a map").
  YamlDocument(std::string source, std::string root_name);
  YamlDocument(const YamlDocument&) = delete;
  YamlDocument& operator=(const YamlDocument&) = delete;

  /// Parses `text`, which must hold at most one YAML document whose root is a map
  /// (an empty text or a null root is an empty map). Throws std::invalid_argument
  /// "source:line: YAML syntax error at column c: ..." for malformed YAML and
  /// "source:line: ... holds N YAML documents, expected one".
  YamlMapReader Root(const std::string& text);

  /// Throws std::invalid_argument "source:line: message" (no line for a null mark).
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& message) const;
  /// Throws on the line of the first of `paths` ("a.b", "a.b[2]") the document
  /// names, else of the nearest enclosing key it names, else without a line.
  [[noreturn]] void Fail(std::initializer_list<std::string> paths, const std::string& message) const;
  /// The 1-based line at which the document names `path`, 0 if it does not.
  int Line(const std::string& path) const;

  /// The name of the text in messages.
  const std::string& source() const { return source_; }
  /// The name of the root map in messages.
  const std::string& root_name() const { return root_name_; }

  /// Remembers where `path` is named (the readers call this).
  void Record(const std::string& path, const YAML::Mark& mark);

 private:
  std::string source_;
  std::string root_name_;
  std::map<std::string, YAML::Mark> lines_;  // key path -> where the document names it
};

/// One value of a document with its key path ("funnel.phi.r0", "parts[2].box") and
/// the line that names it. Converting it fails, naming path, text and expectation.
class YamlValue {
 public:
  /// `node` is named `path` at `mark` in `document` (which must outlive the value).
  YamlValue(YamlDocument* document, YAML::Node node, std::string path, YAML::Mark mark);

  /// The key path, e.g. "policy.action_lower[3]".
  const std::string& path() const { return path_; }
  /// The yaml-cpp node.
  const YAML::Node& node() const { return node_; }
  /// Where the value is named.
  const YAML::Mark& mark() const { return mark_; }
  /// The document the value belongs to.
  YamlDocument* document() const { return document_; }
  /// True for an empty value (`key:` with nothing after it).
  bool IsNull() const { return node_.IsNull(); }

  /// Throws std::invalid_argument "source:line: message" at this value's line.
  [[noreturn]] void Fail(const std::string& message) const;

  /// The scalar's text; fails "path has no value, expected <expected>" or "path is a
  /// sequence, expected <expected>" for anything else.
  const std::string& Scalar(const std::string& expected) const;
  /// A YAML float: decimal or scientific with an optional sign, or .inf/-.inf/.nan
  /// (refused with kFinite). Exact: the text is read as std::from_chars reads it.
  double Number(Finiteness finiteness = Finiteness::kAnyDouble) const;
  /// A whole number in int's range.
  int Int() const;
  /// A whole number in std::int64_t's range.
  std::int64_t Int64() const;
  /// A whole number >= 0.
  std::uint64_t Uint64() const;
  /// true or false (also YAML 1.1's yes/no/on/off).
  bool Bool() const;
  /// Any scalar, as text.
  std::string String() const;
  /// The value converted to T: double (any), int, std::uint64_t, bool or std::string.
  template <class T>
  T As() const;
  /// The scalar when it is one of `options`' names, as its value; else fails
  /// "path = 'text' is not a valid <noun>, expected <expected>".
  template <class T>
  T Choice(const std::vector<std::pair<std::string, T>>& options, const std::string& noun,
           const std::string& expected) const;

  /// The elements of a sequence (any length), each named path[i] at its own line;
  /// `expected` describes the sequence for messages ("a list of layer widths").
  std::vector<YamlValue> Elements(const std::string& expected) const;
  /// As Elements, but exactly `count` of them: "path has 8 entries, expected 9".
  std::vector<YamlValue> Elements(std::size_t count, const std::string& expected) const;
  /// Exactly out->size() numbers into `out` (any vector with size() and operator[],
  /// e.g. an Eigen vector of fixed size).
  template <class Vector>
  void Numbers(Vector* out, Finiteness finiteness = Finiteness::kAnyDouble) const;

  /// For a block that is kept but not read key by key (informational): fails at the
  /// first key given twice in any map inside it, at any depth.
  void RefuseDuplicateKeys() const;

  /// The value as a map (null: an empty map); a scalar or a sequence is refused by
  /// the map's Get() or RefuseUnknownKeys(), which then list the keys asked for.
  YamlMapReader Map() const;

 private:
  YamlDocument* document_;
  YAML::Node node_;
  std::string path_;
  YAML::Mark mark_;
};

/// The keys of one YAML map, checked on construction: every key is a string and
/// none is given twice ("duplicate key 'a.b' (first given at line 3)"). Reading a
/// key marks it known; RefuseUnknownKeys() then fails on any other key, listing the
/// known ones. A value that is not a map reads as an empty one until Get() or
/// RefuseUnknownKeys() refuses it ("activation is a scalar ('3'), expected a map
/// with keys lambda, dwell_time"), so call RefuseUnknownKeys() on every map read.
/// Typical use, keys left out keeping their defaults:
///
///     YamlMapReader r = document.Root(text);
///     s.horizon = r.Optional("horizon", s.horizon);
///     YamlMapReader activation = r.Map("activation");
///     s.lambda = activation.Optional("lambda", s.lambda);
///     activation.RefuseUnknownKeys();
///     r.RefuseUnknownKeys();
class YamlMapReader {
 public:
  /// Reads the map `value` (a null value is an empty map); fails for a key that is
  /// not a string and a key given twice.
  explicit YamlMapReader(const YamlValue& value);

  /// The map's own path ("" for the root).
  const std::string& path() const { return path_; }
  /// The line that names the map (for messages about it as a whole).
  [[noreturn]] void Fail(const std::string& message) const;

  /// The value of `key`, if the map has it; marks `key` known either way.
  std::optional<YamlValue> Find(const std::string& key);
  /// True if the map has `key`; marks it known.
  bool Has(const std::string& key);
  /// The value of `key`; fails "path.key is missing, expected <expected>" without it.
  YamlValue Get(const std::string& key, const std::string& expected);

  /// The value of `key` as T (see YamlValue::As); fails if it is missing.
  template <class T>
  T Required(const std::string& key);
  /// The value of `key` as T, or `fallback` without it.
  template <class T>
  T Optional(const std::string& key, T fallback);
  /// The finite number at `key`, or `fallback` without it.
  double OptionalFinite(const std::string& key, double fallback);
  /// Reads out->size() numbers at `key` into `out` if the map has it; returns whether.
  template <class Vector>
  bool OptionalNumbers(const std::string& key, Vector* out, Finiteness finiteness = Finiteness::kAnyDouble);
  /// The map at `key` (an empty map without it).
  YamlMapReader Map(const std::string& key);

  /// Fails at the first key that was never read: "unknown key 'path.key'; expected
  /// one of <the keys read, in that order>"; fails if the value is not a map.
  void RefuseUnknownKeys() const;

 private:
  struct Entry {
    std::string key;
    YAML::Mark mark;  // of the key
    YAML::Node value;
  };
  std::string Join(const std::string& key) const;
  std::string KnownKeys() const;
  [[noreturn]] void FailNotAMap() const;

  YamlDocument* document_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<Entry> entries_;     // in the document's order
  std::vector<std::string> known_;  // keys asked for, in order
  std::string not_a_map_;           // "x is a scalar ('3')" when the value is no map
};

/// Reads a YAML float scalar's text (decimal or scientific, optional sign, or
/// .inf/-.inf/.nan in YAML's spellings). Returns nothing for other text; sets
/// `*out_of_range` for a number beyond a double's range (1e400).
std::optional<double> ParseYamlDouble(const std::string& text, bool* out_of_range);

// ---------------------------------------------------------------------------
// Templates.

template <class T>
T YamlValue::As() const {
  if constexpr (std::is_same_v<T, double>) {
    return Number();
  } else if constexpr (std::is_same_v<T, int>) {
    return Int();
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return Uint64();
  } else if constexpr (std::is_same_v<T, bool>) {
    return Bool();
  } else {
    static_assert(std::is_same_v<T, std::string>, "YamlValue::As: double, int, std::uint64_t, bool or std::string");
    return String();
  }
}

template <class T>
T YamlValue::Choice(const std::vector<std::pair<std::string, T>>& options, const std::string& noun,
                    const std::string& expected) const {
  const std::string& text = Scalar(expected);
  for (const auto& [name, value] : options) {
    if (text == name) return value;
  }
  Fail(path_ + " = '" + text + "' is not a valid " + noun + ", expected " + expected);
}

template <class Vector>
void YamlValue::Numbers(Vector* out, Finiteness finiteness) const {
  const auto count = static_cast<std::size_t>(out->size());
  const std::vector<YamlValue> elements =
      Elements(count, "a sequence of " + std::to_string(count) + (finiteness == Finiteness::kFinite ? " finite" : "") +
                          " numbers");
  for (std::size_t i = 0; i < count; ++i) (*out)[static_cast<decltype(out->size())>(i)] = elements[i].Number(finiteness);
}

template <class T>
T YamlMapReader::Required(const std::string& key) {
  const char* expected = std::is_same_v<T, std::string> ? "a string"
                         : std::is_same_v<T, bool>      ? "true or false"
                         : std::is_same_v<T, double>    ? "a number"
                                                        : "an integer";
  return Get(key, expected).template As<T>();
}

template <class T>
T YamlMapReader::Optional(const std::string& key, T fallback) {
  const std::optional<YamlValue> value = Find(key);
  return value ? value->template As<T>() : fallback;
}

template <class Vector>
bool YamlMapReader::OptionalNumbers(const std::string& key, Vector* out, Finiteness finiteness) {
  const std::optional<YamlValue> value = Find(key);
  if (value) value->Numbers(out, finiteness);
  return value.has_value();
}

}  // namespace safedock::internal
