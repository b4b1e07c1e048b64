#include "safedock/common/config_schema.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "safedock/common/format.h"

namespace safedock::config {

namespace {

// A bound as text: an integer if it is one ("0", "10000000"), else the shortest exact form.
std::string BoundText(double x) {
  if (std::isfinite(x) && x == std::floor(x) && std::abs(x) < 9007199254740992.0) {
    return std::to_string(static_cast<long long>(x));
  }
  return FormatDouble(x);
}

// One number (double, int64 or uint64 alternative) as text.
std::string NumberText(const FieldValue& number) {
  if (const double* d = std::get_if<double>(&number)) return FormatYamlDouble(*d);
  if (const std::int64_t* i = std::get_if<std::int64_t>(&number)) return std::to_string(*i);
  return std::to_string(std::get<std::uint64_t>(number));
}

// One number as a long double (exact for all three alternatives on x86-64).
long double NumberOf(const FieldValue& number) {
  if (const double* d = std::get_if<double>(&number)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&number)) return static_cast<long double>(*i);
  return static_cast<long double>(std::get<std::uint64_t>(number));
}

// "a, b or c".
std::string OrList(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return text;
}

// The interval of numbers as text ("0 <= gamma <= 1", "gamma > 0"); "" without ends.
std::string IntervalText(const FieldSpec& spec) {
  const FieldRange& r = spec.range;
  if (r.lower && r.upper) {
    return BoundText(r.lower->value) + (r.lower->open ? " < " : " <= ") + spec.key + (r.upper->open ? " < " : " <= ") +
           BoundText(r.upper->value);
  }
  if (r.lower) return spec.key + (r.lower->open ? " > " : " >= ") + BoundText(r.lower->value);
  if (r.upper) return spec.key + (r.upper->open ? " < " : " <= ") + BoundText(r.upper->value);
  return "";
}

bool IsNumeric(FieldKind kind) {
  return kind == FieldKind::kDouble || kind == FieldKind::kInt || kind == FieldKind::kInt64 ||
         kind == FieldKind::kUint64;
}

// Text YAML reads back as the same plain string: safe characters, not a null word.
bool IsPlainString(const std::string& s) {
  if (s.empty() || s == "null" || s == "Null" || s == "NULL" || s == "~") return false;
  if (!(std::isalnum(static_cast<unsigned char>(s[0])) || s[0] == '_' || s[0] == '.' || s[0] == '/')) return false;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (!(std::isalnum(c) || c == '_' || c == '.' || c == '/' || c == '-' || c == '+')) return false;
  }
  return true;
}

// A double-quoted YAML string with escapes.
std::string QuotedString(const std::string& s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') out += std::string("\\") + ch;
    else if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c < 0x20 || c == 0x7f) out += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
    else out += ch;
  }
  return out + "\"";
}

// The name of the alternative a value holds, for "holds a ..., expected ..." messages.
const char* AlternativeName(const FieldValue& value) {
  static constexpr const char* kNames[] = {"number", "integer", "integer >= 0", "bool", "string", "list of numbers",
                                           "list of integers"};
  return kNames[value.index()];
}

// The alternative a kind is held in.
std::size_t AlternativeOf(FieldKind kind) {
  switch (kind) {
    case FieldKind::kDouble: return 0;
    case FieldKind::kInt:
    case FieldKind::kInt64: return 1;
    case FieldKind::kUint64: return 2;
    case FieldKind::kBool: return 3;
    case FieldKind::kString:
    case FieldKind::kChoice: return 4;
    case FieldKind::kDoubleVector: return 5;
    case FieldKind::kIntList: return 6;
  }
  return 0;
}

}  // namespace

std::string FormatFieldValue(const FieldSpec& spec, const FieldValue& value) {
  switch (spec.kind) {
    case FieldKind::kBool: return std::get<bool>(value) ? "true" : "false";
    case FieldKind::kString: {
      const std::string& s = std::get<std::string>(value);
      return IsPlainString(s) ? s : QuotedString(s);
    }
    case FieldKind::kChoice: return std::get<std::string>(value);
    case FieldKind::kDoubleVector: {
      std::string text = "[";
      for (const double x : std::get<std::vector<double>>(value)) {
        text += (text.size() > 1 ? ", " : "") + FormatYamlDouble(x);
      }
      return text + "]";
    }
    case FieldKind::kIntList: {
      std::string text = "[";
      for (const std::int64_t x : std::get<std::vector<std::int64_t>>(value)) {
        text += (text.size() > 1 ? ", " : "") + std::to_string(x);
      }
      return text + "]";
    }
    default: return NumberText(value);
  }
}

std::string DescribeRange(const FieldSpec& spec) {
  switch (spec.kind) {
    case FieldKind::kChoice: return OrList(spec.range.names);
    case FieldKind::kBool: return "true or false";
    case FieldKind::kString: return "";
    case FieldKind::kDoubleVector: {
      const std::string each = IntervalText(spec);
      return std::to_string(spec.size) + " numbers" + (each.empty() ? "" : ", each " + each);
    }
    case FieldKind::kIntList: {
      const FieldRange& r = spec.range;
      std::string count;
      if (r.max_count != std::numeric_limits<std::size_t>::max()) {
        count = std::to_string(r.min_count) + " to " + std::to_string(r.max_count) + " " + spec.items;
      } else if (r.min_count > 0) {
        count = "at least " + std::to_string(r.min_count) + " " + spec.items;
      }
      const std::string each = IntervalText(spec);
      if (each.empty()) return count;
      return count.empty() ? "each " + each : count + ", each " + each;
    }
    default: return IntervalText(spec);
  }
}

std::optional<std::string> CheckFieldNumber(const FieldSpec& spec, const FieldValue& number) {
  if (number.index() > 2) return spec.key + " holds a " + AlternativeName(number) + ", expected a number";
  const long double x = NumberOf(number);
  if (spec.kind == FieldKind::kInt || spec.kind == FieldKind::kIntList) {
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
      return spec.key + " = " + NumberText(number) + " is beyond the range of an int";
    }
  }
  const FieldRange& r = spec.range;
  const bool below = r.lower && !(r.lower->open ? x > r.lower->value : x >= r.lower->value);
  const bool above = r.upper && !(r.upper->open ? x < r.upper->value : x <= r.upper->value);
  if (below || above) return spec.key + " = " + NumberText(number) + " is out of range, expected " + IntervalText(spec);
  return std::nullopt;
}

std::optional<std::string> CheckFieldCount(const FieldSpec& spec, std::size_t count) {
  if (spec.kind == FieldKind::kDoubleVector && count != spec.size) {
    return spec.key + " has " + std::to_string(count) + " entries, expected " + std::to_string(spec.size);
  }
  const FieldRange& r = spec.range;
  if (spec.kind == FieldKind::kIntList && (count < r.min_count || count > r.max_count)) {
    return spec.key + " has " + std::to_string(count) + " " + spec.items + ", expected " +
           (r.max_count == std::numeric_limits<std::size_t>::max()
                ? "at least " + std::to_string(r.min_count)
                : std::to_string(r.min_count) + " to " + std::to_string(r.max_count));
  }
  return std::nullopt;
}

std::optional<std::string> CheckFieldValue(const FieldSpec& spec, const FieldValue& value) {
  const std::size_t alternative = AlternativeOf(spec.kind);
  if (value.index() != alternative) {
    static constexpr const char* kExpected[] = {"a number", "an integer", "an integer >= 0", "true or false",
                                                "a string", "a list of numbers", "a list of integers"};
    return spec.key + " holds a " + AlternativeName(value) + ", expected " + kExpected[alternative];
  }
  if (IsNumeric(spec.kind)) return CheckFieldNumber(spec, value);
  if (spec.kind == FieldKind::kChoice) {
    const std::string& name = std::get<std::string>(value);
    for (const std::string& allowed : spec.range.names) {
      if (name == allowed) return std::nullopt;
    }
    const std::size_t dot = spec.key.rfind('.');
    std::string noun = spec.key.substr(dot == std::string::npos ? 0 : dot + 1);
    for (char& c : noun) c = c == '_' ? ' ' : c;
    return spec.key + " = '" + name + "' is not a valid " + noun + ", expected " + OrList(spec.range.names);
  }
  if (spec.kind == FieldKind::kDoubleVector || spec.kind == FieldKind::kIntList) {
    std::vector<FieldValue> numbers;
    if (spec.kind == FieldKind::kDoubleVector) {
      for (const double x : std::get<std::vector<double>>(value)) numbers.emplace_back(x);
    } else {
      for (const std::int64_t x : std::get<std::vector<std::int64_t>>(value)) numbers.emplace_back(x);
    }
    if (auto message = CheckFieldCount(spec, numbers.size())) return message;
    for (const FieldValue& x : numbers) {
      if (auto message = CheckFieldNumber(spec, x)) return message;
    }
  }
  return std::nullopt;
}

namespace {

struct YamlLine {
  std::string text;     // indented "key: value" or "key:"
  std::string comment;  // "" for none
};

// The comment of a field's line: doc, units, range.
std::string CommentOf(const FieldSpec& spec) {
  std::string comment = spec.doc;
  if (!spec.units.empty()) comment += " [" + spec.units + "]";
  if (spec.kind != FieldKind::kBool && spec.kind != FieldKind::kString) {
    const std::string range = DescribeRange(spec);
    if (!range.empty()) comment += (comment.empty() ? "" : "; ") + range;
  }
  return comment;
}

// The key split at its dots.
std::vector<std::string> Segments(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// The lines of the fields, nested maps opened as their keys require.
std::vector<YamlLine> FieldLines(const std::vector<FieldSpec>& specs, const std::vector<FieldValue>& values,
                                 const std::map<std::string, std::string>& map_comments) {
  std::vector<YamlLine> lines;
  std::vector<std::string> open;  // the maps the previous key is in
  std::set<std::string> closed;   // paths of maps already left
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const std::vector<std::string> parts = Segments(specs[i].key);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    std::string path;
    for (std::size_t d = 0; d < open.size(); ++d) {
      path += (d ? "." : "") + open[d];
      if (d >= common) closed.insert(path);
    }
    open.resize(common);
    path.clear();
    for (std::size_t d = 0; d + 1 < parts.size(); ++d) {
      path += (d ? "." : "") + parts[d];
      if (d < common) continue;
      if (closed.count(path) != 0) {
        throw std::logic_error("the fields of map '" + path + "' are not contiguous (at '" + specs[i].key + "')");
      }
      const auto comment = map_comments.find(path);
      lines.push_back({std::string(2 * d, ' ') + parts[d] + ":", comment == map_comments.end() ? "" : comment->second});
      open.push_back(parts[d]);
    }
    lines.push_back({std::string(2 * open.size(), ' ') + parts.back() + ": " + FormatFieldValue(specs[i], values.at(i)),
                     CommentOf(specs[i])});
  }
  return lines;
}

// '|' escaped for a Markdown table cell.
std::string Cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string WriteYamlFields(const std::vector<FieldSpec>& specs, const std::vector<FieldValue>& values,
                            const std::vector<std::string>& header, const YamlLayout& layout) {
  const std::vector<YamlLine> lines = FieldLines(specs, values, layout.map_comments);
  std::size_t width = 0;
  for (const YamlLine& line : lines) width = line.comment.empty() ? width : std::max(width, line.text.size());
  width = layout.align_comments ? std::min<std::size_t>(width, 32) + 2 : 0;
  std::ostringstream out;
  for (const std::string& h : header) out << "# " << h << "\n";
  for (const YamlLine& line : lines) {
    out << line.text;
    if (!line.comment.empty()) {
      out << std::string(line.text.size() < width ? width - line.text.size() : 2, ' ') << "# " << line.comment;
    }
    out << "\n";
  }
  return out.str();
}

std::string RenderMarkdownTable(const std::vector<FieldSpec>& specs, const std::vector<FieldValue>& defaults) {
  std::ostringstream out;
  out << "| key | default | range | units | meaning |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const FieldSpec& s = specs[i];
    const std::string range = DescribeRange(s);
    out << "| `" << s.key << "` | `" << Cell(FormatFieldValue(s, defaults.at(i))) << "` | "
        << Cell(range.empty() ? "any" : range) << " | " << Cell(s.units) << " | " << Cell(s.doc) << " |\n";
  }
  return out.str();
}

}  // namespace safedock::config
