#include "safedock/common/internal/config_schema_yaml.h"

namespace safedock::internal {

using config::FieldKind;
using config::FieldSpec;
using config::FieldValue;

namespace {

// Fails at `value`'s line with `message`, if there is one.
void FailIf(const YamlValue& value, const std::optional<std::string>& message) {
  if (message) value.Fail(*message);
}

// An int list: its length checked from the sequence before its elements are read.
FieldValue ReadIntList(const FieldSpec& spec, const YamlValue& value, const FieldValue* example) {
  if (value.node().IsSequence()) FailIf(value, config::CheckFieldCount(spec, value.node().size()));
  std::string expected = "a list of " + spec.items;
  if (example != nullptr && example->index() == 6 && !std::get<std::vector<std::int64_t>>(*example).empty()) {
    expected += ", e.g. " + config::FormatFieldValue(spec, *example);
  }
  std::vector<std::int64_t> list;
  for (const YamlValue& element : value.Elements(expected)) {
    list.push_back(element.Int());
    FailIf(element, config::CheckFieldNumber(spec, list.back()));
  }
  return list;
}

// A vector of spec.size numbers, each range-checked at its own line.
FieldValue ReadDoubleVector(const FieldSpec& spec, const YamlValue& value) {
  std::vector<double> numbers;
  for (const YamlValue& element :
       value.Elements(spec.size, "a sequence of " + std::to_string(spec.size) + " numbers")) {
    numbers.push_back(element.Number());
    FailIf(element, config::CheckFieldNumber(spec, numbers.back()));
  }
  return numbers;
}

}  // namespace

FieldValue ReadFieldValue(const FieldSpec& spec, const YamlValue& value, const FieldValue* example) {
  FieldValue result;
  switch (spec.kind) {
    case FieldKind::kIntList: return ReadIntList(spec, value, example);
    case FieldKind::kDoubleVector: return ReadDoubleVector(spec, value);
    case FieldKind::kDouble: result = value.Number(); break;
    case FieldKind::kInt: result = std::int64_t{value.Int()}; break;
    case FieldKind::kInt64: result = value.Int64(); break;
    case FieldKind::kUint64: result = value.Uint64(); break;
    case FieldKind::kBool: result = value.Bool(); break;
    case FieldKind::kString: result = value.String(); break;
    case FieldKind::kChoice: result = value.Scalar(config::DescribeRange(spec)); break;
  }
  FailIf(value, config::CheckFieldValue(spec, result));
  return result;
}

FieldReader::FieldReader(YamlMapReader* root) : root_(root) {}

YamlMapReader& FieldReader::Map(const std::string& path) {
  if (path.empty()) return *root_;
  for (auto& [p, reader] : maps_) {
    if (p == path) return *reader;
  }
  const std::size_t dot = path.rfind('.');
  YamlMapReader& parent = Map(dot == std::string::npos ? std::string() : path.substr(0, dot));
  auto reader = std::make_unique<YamlMapReader>(parent.Map(path.substr(dot == std::string::npos ? 0 : dot + 1)));
  maps_.emplace_back(path, std::move(reader));
  return *maps_.back().second;
}

std::optional<FieldValue> FieldReader::Read(const FieldSpec& spec, const FieldValue* example) {
  const std::size_t dot = spec.key.rfind('.');
  YamlMapReader& map = Map(dot == std::string::npos ? std::string() : spec.key.substr(0, dot));
  const std::optional<YamlValue> value = map.Find(spec.key.substr(dot == std::string::npos ? 0 : dot + 1));
  if (!value) return std::nullopt;
  return ReadFieldValue(spec, *value, example);
}

void FieldReader::RefuseUnknownKeys() const {
  for (const auto& [path, reader] : maps_) reader->RefuseUnknownKeys();
  root_->RefuseUnknownKeys();
}

}  // namespace safedock::internal
