#include "safedock/common/internal/yaml_reader.h"

#include <yaml-cpp/eventhandler.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace safedock::internal {

namespace {

// What a node is, for "is <kind>, expected ..." messages.
std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return "a scalar ('" + node.Scalar() + "')";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: break;
  }
  return "empty";
}

// std::from_chars takes no leading '+'; YAML does.
std::string_view WithoutPlus(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

// The whole number `text` spells (an optional sign, digits): nothing for other text;
// sets `*out_of_range` (and returns nothing) beyond std::int64_t.
std::optional<std::int64_t> ParseInteger(const std::string& text, bool* out_of_range) {
  const std::string_view digits = WithoutPlus(text);
  std::int64_t value = 0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  *out_of_range = false;
  if (digits.empty() || result.ptr != digits.data() + digits.size()) return std::nullopt;
  if (result.ec == std::errc::result_out_of_range) *out_of_range = true;
  if (result.ec != std::errc()) return std::nullopt;
  return value;
}

// Refuses what yaml-cpp 0.7's LoadAll never returns from: a ',' at the top level
// (yaml-cpp issue 1040, found by tests/fuzz). Its parser reads a null document there
// without taking the token, so LoadAll adds null documents until memory runs out. This
// handler sees each document's start: one that starts where the previous one did is
// that loop.
class StalledDocumentCheck final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (started_ && mark.pos == last_start_.pos) {
      throw YAML::ParserException(mark, "unexpected ',' outside a flow sequence or map");
    }
    started_ = true;
    last_start_ = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  bool started_ = false;
  YAML::Mark last_start_;
};

// YAML::LoadAll(text), refusing the input it would loop on.
std::vector<YAML::Node> LoadAllDocuments(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  StalledDocumentCheck check;
  while (parser.HandleNextDocument(check)) {
  }
  return YAML::LoadAll(text);
}

}  // namespace

std::optional<double> ParseYamlDouble(const std::string& full_text, bool* out_of_range) {
  *out_of_range = false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr std::pair<std::string_view, double> kSpecial[] = {
      {".inf", kInf},   {".Inf", kInf},   {".INF", kInf},   {"+.inf", kInf}, {"+.Inf", kInf}, {"+.INF", kInf},
      {"-.inf", -kInf}, {"-.Inf", -kInf}, {"-.INF", -kInf}, {".nan", kNaN},  {".NaN", kNaN},  {".NAN", kNaN}};
  for (const auto& [name, value] : kSpecial) {
    if (full_text == name) return value;
  }
  const std::string_view text = WithoutPlus(full_text);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::general);
  if (result.ptr != text.data() + text.size()) return std::nullopt;
  *out_of_range = result.ec == std::errc::result_out_of_range;
  if (result.ec != std::errc()) return std::nullopt;
  return value;
}

// ---------------------------------------------------------------------------
// YamlDocument

YamlDocument::YamlDocument(std::string source, std::string root_name)
    : source_(std::move(source)), root_name_(std::move(root_name)) {}

YamlMapReader YamlDocument::Root(const std::string& text) {
  std::vector<YAML::Node> documents;
  try {
    documents = LoadAllDocuments(text);
  } catch (const YAML::Exception& e) {
    Fail(e.mark, "YAML syntax error" +
                     (e.mark.is_null() ? std::string() : " at column " + std::to_string(e.mark.column + 1)) + ": " +
                     e.msg);
  }
  if (documents.size() > 1) {
    Fail(documents[1].Mark(), root_name_ + " holds " + std::to_string(documents.size()) +
                                  " YAML documents, expected one");
  }
  const YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
  return YamlMapReader(YamlValue(this, root, "", root.Mark()));
}

void YamlDocument::Fail(const YAML::Mark& mark, const std::string& message) const {
  if (mark.is_null() || mark.line < 0) throw std::invalid_argument(source_ + ": " + message);
  throw std::invalid_argument(source_ + ":" + std::to_string(mark.line + 1) + ": " + message);
}

void YamlDocument::Fail(std::initializer_list<std::string> paths, const std::string& message) const {
  for (const std::string& path : paths) {
    if (const auto it = lines_.find(path); it != lines_.end()) Fail(it->second, message);
  }
  for (std::string path : paths) {
    while (!path.empty()) {
      if (const auto it = lines_.find(path); it != lines_.end()) Fail(it->second, message);
      const auto cut = path.find_last_of(".[");
      path = cut == std::string::npos ? std::string() : path.substr(0, cut);
    }
  }
  Fail(YAML::Mark::null_mark(), message);
}

int YamlDocument::Line(const std::string& path) const {
  const auto it = lines_.find(path);
  return it == lines_.end() || it->second.is_null() ? 0 : it->second.line + 1;
}

void YamlDocument::Record(const std::string& path, const YAML::Mark& mark) { lines_[path] = mark; }

// ---------------------------------------------------------------------------
// YamlValue

YamlValue::YamlValue(YamlDocument* document, YAML::Node node, std::string path, YAML::Mark mark)
    : document_(document), node_(std::move(node)), path_(std::move(path)), mark_(mark) {}

void YamlValue::Fail(const std::string& message) const { document_->Fail(mark_, message); }

const std::string& YamlValue::Scalar(const std::string& expected) const {
  if (node_.IsNull() || !node_.IsDefined()) Fail(path_ + " has no value, expected " + expected);
  if (!node_.IsScalar()) Fail(path_ + " is " + Describe(node_) + ", expected " + expected);
  return node_.Scalar();
}

double YamlValue::Number(Finiteness finiteness) const {
  const bool finite = finiteness == Finiteness::kFinite;
  const std::string& text = Scalar(finite ? "a finite number" : "a number");
  bool out_of_range = false;
  const std::optional<double> value = ParseYamlDouble(text, &out_of_range);
  if (out_of_range) Fail(path_ + " = '" + text + "' is beyond the range of a double");
  if (!value) Fail(path_ + " = '" + text + "' is not a number");
  if (finite && !std::isfinite(*value)) Fail(path_ + " = '" + text + "' is not finite, expected a finite number");
  return *value;
}

std::int64_t YamlValue::Int64() const {
  const std::string& text = Scalar("an integer");
  bool out_of_range = false;
  const std::optional<std::int64_t> value = ParseInteger(text, &out_of_range);
  if (!value && !out_of_range) Fail(path_ + " = '" + text + "' is not an integer");
  if (out_of_range) Fail(path_ + " = '" + text + "' is beyond the range of a 64-bit integer");
  return *value;
}

int YamlValue::Int() const {
  const std::string& text = Scalar("an integer");
  bool out_of_range = false;
  const std::optional<std::int64_t> value = ParseInteger(text, &out_of_range);
  if (!value && !out_of_range) Fail(path_ + " = '" + text + "' is not an integer");
  if (out_of_range || *value < std::numeric_limits<int>::min() || *value > std::numeric_limits<int>::max()) {
    Fail(path_ + " = '" + text + "' is beyond the range of an int");
  }
  return static_cast<int>(*value);
}

std::uint64_t YamlValue::Uint64() const {
  const std::string& text = Scalar("an integer >= 0");
  const std::string_view digits = WithoutPlus(text);
  std::uint64_t value = 0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || digits[0] == '-' || result.ptr != digits.data() + digits.size() ||
      (result.ec != std::errc() && result.ec != std::errc::result_out_of_range)) {
    Fail(path_ + " = '" + text + "' is not an integer >= 0");
  }
  if (result.ec == std::errc::result_out_of_range) Fail(path_ + " = '" + text + "' is beyond 2^64 - 1");
  return value;
}

bool YamlValue::Bool() const {
  const std::string& text = Scalar("true or false");
  bool value = false;
  if (!YAML::convert<bool>::decode(node_, value)) {
    Fail(path_ + " = '" + text + "' is not a boolean, expected true or false");
  }
  return value;
}

std::string YamlValue::String() const { return Scalar("a string"); }

std::vector<YamlValue> YamlValue::Elements(const std::string& expected) const {
  if (node_.IsNull() || !node_.IsDefined()) Fail(path_ + " has no value, expected " + expected);
  if (!node_.IsSequence()) Fail(path_ + " is " + Describe(node_) + ", expected " + expected);
  std::vector<YamlValue> elements;
  elements.reserve(node_.size());
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node element = node_[i];
    // A missing element's mark points past it: use the sequence's line then.
    const YAML::Mark mark = element.IsNull() || element.Mark().is_null() ? mark_ : element.Mark();
    std::string path = path_ + "[" + std::to_string(i) + "]";
    document_->Record(path, mark);
    elements.emplace_back(document_, element, std::move(path), mark);
  }
  return elements;
}

std::vector<YamlValue> YamlValue::Elements(std::size_t count, const std::string& expected) const {
  std::vector<YamlValue> elements = Elements(expected);
  if (elements.size() != count) {
    Fail(path_ + " has " + std::to_string(elements.size()) + " entries, expected " + std::to_string(count));
  }
  return elements;
}

YamlMapReader YamlValue::Map() const { return YamlMapReader(*this); }

void YamlValue::RefuseDuplicateKeys() const {
  if (node_.IsSequence()) {
    for (const YamlValue& element : Elements("a sequence")) element.RefuseDuplicateKeys();
  } else if (node_.IsMap()) {
    YamlMapReader map(*this);  // refuses this map's duplicates
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar()) continue;  // refused by the map already
      map.Find(entry.first.Scalar())->RefuseDuplicateKeys();
    }
  }
}

// ---------------------------------------------------------------------------
// YamlMapReader

YamlMapReader::YamlMapReader(const YamlValue& value)
    : document_(value.document()), path_(value.path()), mark_(value.mark()) {
  const YAML::Node& node = value.node();
  const std::string name = path_.empty() ? document_->root_name() : path_;
  if (node.IsNull() || !node.IsDefined()) return;
  if (!node.IsMap()) {
    // Refused by Get or RefuseUnknownKeys, which then know the keys to list.
    not_a_map_ = name + " is " + Describe(node);
    return;
  }
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) document_->Fail(key.Mark(), "a key of " + name + " is not a string");
    for (const Entry& seen : entries_) {
      if (seen.key == key.Scalar()) {
        document_->Fail(key.Mark(), "duplicate key '" + Join(key.Scalar()) + "' (first given at line " +
                                        std::to_string(seen.mark.line + 1) + ")");
      }
    }
    entries_.push_back(Entry{key.Scalar(), key.Mark(), entry.second});
    document_->Record(Join(key.Scalar()), key.Mark());
  }
}

std::string YamlMapReader::Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlMapReader::Fail(const std::string& message) const { document_->Fail(mark_, message); }

std::optional<YamlValue> YamlMapReader::Find(const std::string& key) {
  bool known = false;
  for (const std::string& k : known_) known = known || k == key;
  if (!known) known_.push_back(key);
  for (const Entry& entry : entries_) {
    if (entry.key == key) return YamlValue(document_, entry.value, Join(key), entry.mark);
  }
  return std::nullopt;
}

bool YamlMapReader::Has(const std::string& key) { return Find(key).has_value(); }

YamlValue YamlMapReader::Get(const std::string& key, const std::string& expected) {
  std::optional<YamlValue> value = Find(key);
  if (!not_a_map_.empty()) FailNotAMap();
  if (!value) Fail(Join(key) + " is missing, expected " + expected);
  return *std::move(value);
}

double YamlMapReader::OptionalFinite(const std::string& key, double fallback) {
  const std::optional<YamlValue> value = Find(key);
  return value ? value->Number(Finiteness::kFinite) : fallback;
}

YamlMapReader YamlMapReader::Map(const std::string& key) {
  const std::optional<YamlValue> value = Find(key);
  return value ? value->Map() : YamlMapReader(YamlValue(document_, YAML::Node(), Join(key), mark_));
}

std::string YamlMapReader::KnownKeys() const {
  std::string list;
  for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
  return list;
}

void YamlMapReader::FailNotAMap() const {
  Fail(not_a_map_ + ", expected a map" + (known_.empty() ? std::string() : " with keys " + KnownKeys()));
}

void YamlMapReader::RefuseUnknownKeys() const {
  if (!not_a_map_.empty()) FailNotAMap();
  for (const Entry& entry : entries_) {
    bool known = false;
    for (const std::string& k : known_) known = known || k == entry.key;
    if (known) continue;
    document_->Fail(entry.mark, "unknown key '" + Join(entry.key) + "'; expected " +
                                    (known_.empty() ? std::string("no keys") : "one of " + KnownKeys()));
  }
}

}  // namespace safedock::internal
