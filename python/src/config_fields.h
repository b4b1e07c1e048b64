#pragma once
/// @file
/// Python properties generated from a config's field table (common/config_schema.h):
/// one property per field, getting and setting through the table, so a config class
/// in Python has exactly the keys of its YAML file.

#include <pybind11/pybind11.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "safedock/common/config_schema.h"

namespace safedock::python {

/// The Python value of a FieldValue: float, int, bool, str, or a list (of floats or ints).
pybind11::object FieldToPython(const config::FieldValue& value);
/// `value` converted to `spec`'s kind and checked against its range (without
/// `check_ranges`: only a choice's names and a vector's length). Throws
/// pybind11::type_error "<where> takes <what>, got <type>" for a wrong type and
/// std::invalid_argument "<where>: <key> = <value> is out of range, expected <range>".
config::FieldValue FieldFromPython(const config::FieldSpec& spec, pybind11::handle value, const std::string& where,
                                   bool check_ranges = true);
/// The Python name of a field: `renames[key]` if there is one, else the key with
/// dots as underscores ("integrator.rtol" -> "integrator_rtol").
std::string PythonFieldName(const std::string& key, const std::map<std::string, std::string>& renames);
/// The property's docstring: the field's doc, units, range and YAML key.
std::string FieldDocstring(const config::FieldSpec& spec);
/// A list of dicts {key, name, kind, default, range, units, doc}, one per spec: what
/// a class's `fields()` returns.
pybind11::list FieldDescriptions(const std::vector<config::FieldSpec>& specs,
                                 const std::vector<config::FieldValue>& defaults,
                                 const std::map<std::string, std::string>& renames);

/// Defines on `c` one property per field of `table` (which must outlive the module:
/// a static table), named by PythonFieldName, but for the keys in `by_hand` (whose
/// properties the caller defines), and a static `fields()` describing every field.
/// A set value is converted and, with `check_ranges`, range-checked at once (else, and
/// for checks across fields, validate() checks); `class_name` prefixes the messages
/// ("TrainingConfig.gamma: ...").
template <class Config>
void DefFieldProperties(pybind11::class_<Config>& c, const config::FieldTable<Config>& table,
                        const std::map<std::string, std::string>& renames, const std::string& class_name,
                        const std::set<std::string>& by_hand = {}, bool check_ranges = true) {
  for (const config::Field<Config>& field : table) {
    if (by_hand.count(field.spec.key) != 0) continue;
    const config::Field<Config>* f = &field;
    const std::string name = PythonFieldName(field.spec.key, renames);
    const std::string where = class_name + "." + name;
    c.def_property(
        name.c_str(), [f](const Config& config) { return FieldToPython(f->get(config)); },
        [f, where, check_ranges](Config& config, pybind11::handle value) {
          f->set(config, FieldFromPython(f->spec, value, where, check_ranges));
        },
        FieldDocstring(field.spec).c_str());
  }
  c.def_static(
      "fields",
      [&table, renames] { return FieldDescriptions(config::Specs(table), config::Values(table, Config{}), renames); },
      "One dict per YAML key: key, name (of its property), kind, default, range, units, doc.");
}

}  // namespace safedock::python
