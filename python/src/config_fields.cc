#include "config_fields.h"

#include <pybind11/stl.h>

#include <cstdint>
#include <vector>

namespace py = pybind11;

namespace safedock::python {

using config::FieldKind;
using config::FieldSpec;
using config::FieldValue;

namespace {

// What a kind takes, for type errors.
const char* Takes(FieldKind kind) {
  switch (kind) {
    case FieldKind::kDouble: return "a number";
    case FieldKind::kInt:
    case FieldKind::kInt64: return "an integer";
    case FieldKind::kUint64: return "an integer >= 0";
    case FieldKind::kBool: return "True or False";
    case FieldKind::kString: return "a string";
    case FieldKind::kChoice: return "a name (str)";
    case FieldKind::kDoubleVector: return "a sequence of numbers";
    case FieldKind::kIntList: return "a list of integers";
  }
  return "a value";
}

const char* KindName(FieldKind kind) {
  static constexpr const char* kNames[] = {"double", "int", "int64", "uint64", "bool", "string", "choice",
                                           "double vector", "int list"};
  return kNames[static_cast<int>(kind)];
}

// `value` as the FieldValue alternative of `kind` (pybind11's casts; throws py::cast_error).
FieldValue Convert(FieldKind kind, py::handle value) {
  switch (kind) {
    case FieldKind::kDouble: return value.cast<double>();
    case FieldKind::kInt:
    case FieldKind::kInt64: return value.cast<std::int64_t>();
    case FieldKind::kUint64: return value.cast<std::uint64_t>();
    case FieldKind::kBool: return value.cast<bool>();
    case FieldKind::kString:
    case FieldKind::kChoice: return value.cast<std::string>();
    case FieldKind::kDoubleVector: return value.cast<std::vector<double>>();
    case FieldKind::kIntList: return value.cast<std::vector<std::int64_t>>();
  }
  throw std::logic_error("unknown field kind");
}

// Throws "<where> takes <what>, got <type>".
[[noreturn]] void RefuseType(const FieldSpec& spec, py::handle value, const std::string& where) {
  throw py::type_error(where + " takes " + Takes(spec.kind) + ", got " +
                       std::string(py::str(value.get_type().attr("__name__"))));
}

}  // namespace

py::object FieldToPython(const FieldValue& value) {
  return std::visit([](const auto& v) { return py::cast(v); }, value);
}

FieldValue FieldFromPython(const FieldSpec& spec, py::handle value, const std::string& where, bool check_ranges) {
  // A str is a sequence too, and an int is not a bool: refuse both before casting.
  const bool is_str = py::isinstance<py::str>(value);
  const bool is_list = spec.kind == FieldKind::kDoubleVector || spec.kind == FieldKind::kIntList;
  const bool wants_str = spec.kind == FieldKind::kString || spec.kind == FieldKind::kChoice;
  if ((is_list && is_str) || (spec.kind == FieldKind::kBool && !py::isinstance<py::bool_>(value))) {
    RefuseType(spec, value, where);
  }
  FieldValue converted;
  try {
    if (wants_str && !is_str) throw py::cast_error();
    converted = Convert(spec.kind, value);
  } catch (const py::cast_error&) {
    RefuseType(spec, value, where);
  }
  FieldSpec checked = spec;
  if (!check_ranges) {
    checked.range.lower.reset();
    checked.range.upper.reset();
  }
  if (const auto message = config::CheckFieldValue(checked, converted))
    throw std::invalid_argument(where + ": " + *message);
  return converted;
}

std::string PythonFieldName(const std::string& key, const std::map<std::string, std::string>& renames) {
  if (const auto it = renames.find(key); it != renames.end()) return it->second;
  std::string name = key;
  for (char& c : name) c = c == '.' ? '_' : c;
  return name;
}

std::string FieldDocstring(const FieldSpec& spec) {
  std::string doc = spec.doc;
  if (!spec.units.empty()) doc += " [" + spec.units + "]";
  const std::string range = config::DescribeRange(spec);
  if (!range.empty()) doc += "; " + range;
  return doc + " (YAML key '" + spec.key + "').";
}

py::list FieldDescriptions(const std::vector<FieldSpec>& specs, const std::vector<FieldValue>& defaults,
                           const std::map<std::string, std::string>& renames) {
  py::list list;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const FieldSpec& s = specs[i];
    py::dict d;
    d["key"] = s.key;
    d["name"] = PythonFieldName(s.key, renames);
    d["kind"] = KindName(s.kind);
    d["default"] = FieldToPython(defaults.at(i));
    d["range"] = config::DescribeRange(s);
    d["units"] = s.units;
    d["doc"] = s.doc;
    list.append(d);
  }
  return list;
}

}  // namespace safedock::python
