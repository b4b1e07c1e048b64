#pragma once
/// @file
/// Reading the fields of a schema (common/config_schema.h) from YAML: FieldReader and
/// ReadFields. Private to the library, as yaml_reader.h (its interface uses it).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "safedock/common/config_schema.h"
#include "safedock/common/internal/yaml_reader.h"

namespace safedock::internal {

/// Reads schema fields from a root map and the nested maps their dotted keys name,
/// each map opened once. Every value is converted (wrong types refused at its line,
/// as YamlValue does) and checked against its spec's range at the line of the value
/// (or of the offending element): "source:line: key = value is out of range, expected
/// <range>". A list longer than its range allows is refused from its length, before its
/// elements are read. Keys given twice are refused by the maps (YamlMapReader).
class FieldReader {
 public:
  /// Reads from `root` (which must outlive the reader).
  explicit FieldReader(YamlMapReader* root);

  /// The checked value of `spec` if the document has its key, else nothing (the key is
  /// marked known either way). `example`, if given, is shown in a list's "expected a
  /// list of <items>, e.g. [256, 256]".
  std::optional<config::FieldValue> Read(const config::FieldSpec& spec, const config::FieldValue* example = nullptr);
  /// The reader of the map at dotted `path` ("" is the root), for keys read by hand.
  YamlMapReader& Map(const std::string& path);
  /// RefuseUnknownKeys on every nested map opened, then on the root: call it after
  /// every key (of the table and any read by hand) has been read.
  void RefuseUnknownKeys() const;

 private:
  YamlMapReader* root_;
  std::vector<std::pair<std::string, std::unique_ptr<YamlMapReader>>> maps_;  // path -> its reader, in opening order
};

/// `value` converted to `spec`'s kind and range-checked (FieldReader::Read's checks).
config::FieldValue ReadFieldValue(const config::FieldSpec& spec, const YamlValue& value,
                                  const config::FieldValue* example = nullptr);

/// Reads every field of `table` that the document has into `config` (fields left out
/// keep their values). Does not refuse unknown keys: call reader.RefuseUnknownKeys().
template <class Config>
void ReadFields(FieldReader& reader, const config::FieldTable<Config>& table, Config* config) {
  for (const config::Field<Config>& field : table) {
    const config::FieldValue current = field.get(*config);
    if (const std::optional<config::FieldValue> value = reader.Read(field.spec, &current)) field.set(*config, *value);
  }
}

}  // namespace safedock::internal
