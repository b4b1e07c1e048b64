#include "safedock/diagrams/docking/docking_scenario.h"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "safedock/systems/control/funnel_controller.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/docking/paper_reference.h"
#include "safedock/systems/control/sampled_policy.h"

namespace safedock {

DockingScenario::DockingScenario() {
  const auto [lower, upper] = SampledPolicy::SeedActionBounds();
  action_lower = lower;
  action_upper = upper;
  integrator.integrator = IntegratorScheme::kDopri5;
  integrator.rtol = 1e-6;
  integrator.atol = 1e-8;
  integrator.max_step = 0.05;
}

namespace {

// The shortest text that reads back as exactly `v` (std::to_chars' round-trip form).
std::string ShortestText(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), v);
  return std::string(buffer, result.ptr);
}

// `v` as a YAML float that reads back exactly: always with a '.' (or .inf/.nan), so
// that YAML 1.1 readers (e.g. PyYAML) also see a float, never an int or a string.
std::string YamlDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::string text = ShortestText(v);
  const auto e = text.find('e');
  if (text.find('.') == std::string::npos) text.insert(e == std::string::npos ? text.size() : e, ".0");
  return text;
}

// Six significant digits: for derived quantities (|e1|, phi(0)) in messages.
std::string ShortText(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Reads a YAML float scalar: decimal or scientific notation with an optional sign,
// or YAML's .inf, -.inf, .nan. Returns nothing for any other text, setting
// `out_of_range` if it is a number beyond a double's range (e.g. 1e400).
std::optional<double> ParseDouble(std::string_view text, bool* out_of_range) {
  *out_of_range = false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  static constexpr std::pair<std::string_view, double> kSpecial[] = {
      {".inf", kInf},   {".Inf", kInf},   {".INF", kInf},   {"+.inf", kInf}, {"+.Inf", kInf}, {"+.INF", kInf},
      {"-.inf", -kInf}, {"-.Inf", -kInf}, {"-.INF", -kInf}, {".nan", kNaN},  {".NaN", kNaN},  {".NAN", kNaN}};
  for (const auto& [name, value] : kSpecial) {
    if (text == name) return value;
  }
  // std::from_chars takes no leading '+'.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::general);
  if (result.ptr != text.data() + text.size()) return std::nullopt;
  *out_of_range = result.ec == std::errc::result_out_of_range;
  if (result.ec != std::errc()) return std::nullopt;
  return value;
}

// "a.b" + "c" -> "a.b.c"; "" + "c" -> "c".
std::string Join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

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

// Turns a check's message into the exception: `paths` name the keys the message is
// about, most relevant first (the parser uses them to find a line).
using Reporter = std::function<void(std::initializer_list<std::string> paths, const std::string& message)>;

// Checks one value; `condition` is the expected range, as in "0 < lambda < 1".
void Require(bool ok, double value, const std::string& path, const std::string& condition, const Reporter& fail) {
  if (!ok) fail({path}, path + " = " + ShortestText(value) + " is out of range, expected " + condition);
}

// The short name of a key path ("activation.lambda" -> "lambda").
std::string Leaf(const std::string& path) {
  return path.substr(path.rfind('.') + 1);
}

void RequirePositive(double value, const std::string& path, const Reporter& fail) {
  Require(value > 0.0 && std::isfinite(value), value, path, "0 < " + Leaf(path) + " < inf", fail);
}

void RequireNonNegative(double value, const std::string& path, const Reporter& fail) {
  Require(value >= 0.0 && std::isfinite(value), value, path, "0 <= " + Leaf(path) + " < inf", fail);
}

template <int N>
void RequireFinite(const Eigen::Matrix<double, N, 1>& v, const std::string& path, const Reporter& fail) {
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) {
      const std::string element = path + "[" + std::to_string(i) + "]";
      fail({element},
           element + " = " + ShortestText(v[i]) + " is not finite, expected " + std::to_string(N) + " finite numbers");
    }
  }
}

// All value checks, shared by the parser (which adds lines) and ValidateDockingScenario.
void Check(const DockingScenario& s, const Reporter& fail) {
  const FunnelSpec& f = s.funnel;
  if (f.kind == FunnelSpec::Kind::kConstant) {
    RequirePositive(f.phi, "funnel.phi.value", fail);
  } else if (f.kind == FunnelSpec::Kind::kExponential) {
    // Only the parameters of the chosen type are checked; the others are unused.
    RequirePositive(f.r_inf, "funnel.phi.r_inf", fail);
    if (!(f.r0 >= f.r_inf) || !std::isfinite(f.r0)) {
      fail({"funnel.phi.r0", "funnel.phi.r_inf"}, "funnel.phi.r0 = " + ShortestText(f.r0) +
                                                      " is out of range, expected r_inf (" + ShortestText(f.r_inf) +
                                                      ") <= r0 < inf");
    }
    RequireNonNegative(f.c, "funnel.phi.c", fail);
  } else {
    fail({"funnel.phi.type"}, "funnel.phi.type is not a valid type, expected constant or exponential");
  }

  RequirePositive(s.cbf.k0, "safety_filter.cbf.k0", fail);
  RequirePositive(s.cbf.k1, "safety_filter.cbf.k1", fail);
  Require(s.cbf.margin >= 0.0 && s.cbf.margin < 1.0, s.cbf.margin, "safety_filter.cbf.margin", "0 <= margin < 1", fail);
  Require(s.lambda > 0.0 && s.lambda < 1.0, s.lambda, "activation.lambda", "0 < lambda < 1", fail);
  RequirePositive(s.dwell_time, "activation.dwell_time", fail);

  RequirePositive(s.policy_period, "policy.period", fail);
  RequireFinite(s.action_lower, "policy.action_lower", fail);
  RequireFinite(s.action_upper, "policy.action_upper", fail);
  for (int i = 0; i < 9; ++i) {
    if (!(s.action_lower[i] <= s.action_upper[i])) {
      const std::string index = "[" + std::to_string(i) + "]";
      fail({"policy.action_lower" + index, "policy.action_upper" + index},
           "policy.action_lower" + index + " = " + ShortestText(s.action_lower[i]) + " is above policy.action_upper" +
               index + " = " + ShortestText(s.action_upper[i]) + ", expected action_lower <= action_upper elementwise");
    }
  }

  RequirePositive(s.horizon, "horizon", fail);
  if (s.reference.empty()) fail({"reference"}, "reference is empty, expected 'paper' or the path of a reference file");
  RequireFinite(s.initial_state, "initial_state", fail);

  const SimulatorConfig& c = s.integrator;
  switch (c.integrator) {
    case IntegratorScheme::kCvodeBdf:
    case IntegratorScheme::kCvodeAdams:
    case IntegratorScheme::kArkodeErk:
    case IntegratorScheme::kRk4:
    case IntegratorScheme::kDopri5: break;
    default:
      fail({"integrator.scheme"},
           "integrator.scheme = " + std::to_string(static_cast<int>(c.integrator)) +
               " is not a valid scheme, expected one of cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5");
  }
  RequirePositive(c.rtol, "integrator.rtol", fail);
  RequirePositive(c.atol, "integrator.atol", fail);
  RequireNonNegative(c.max_step, "integrator.max_step", fail);
  RequireNonNegative(c.min_step, "integrator.min_step", fail);
  if (c.max_step > 0.0 && c.min_step > c.max_step) {
    fail({"integrator.min_step", "integrator.max_step"}, "integrator.min_step = " + ShortestText(c.min_step) +
                                                             " is out of range, expected min_step <= max_step (" +
                                                             ShortestText(c.max_step) + ") when max_step > 0");
  }
  RequirePositive(c.fixed_step, "integrator.fixed_step", fail);
  RequirePositive(c.witness_tolerance, "integrator.witness_tolerance", fail);

  RequireNonNegative(s.log_period, "log_period", fail);  // 0: no trajectory log

  // The funnel theorem's precondition: the error starts inside the funnel. It is
  // checked even with the funnel off (pure RL): the error would then start outside
  // the funnel too, a violation at t = 0. A planned reference file is read by
  // another component, so only the paper reference is checked here.
  if (s.reference != "paper") return;
  const double phi0 = f.kind == FunnelSpec::Kind::kConstant
                          ? FunnelFunction::Constant(f.phi).phi(0.0)
                          : FunnelFunction::ExponentiallyShrinking(f.r0, f.r_inf, f.c).phi(0.0);
  const PaperReference reference;
  Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9), u(9);
  reference.Evaluate(0.0, y_ref, y_ref_dot, y_ref_ddot);
  const Eigen::VectorXd e = s.initial_state.head<9>() - y_ref;
  const Eigen::VectorXd e_dot = s.initial_state.tail<9>() - y_ref_dot;
  const FunnelController::ErrorNorms norms = FunnelController::Compute(phi0, e, e_dot, u);
  if (!norms.inside()) {
    // e2 is undefined once |e1| >= 1: report e1 then.
    const bool e1 = !(norms.e1_norm < 1.0);
    fail({"initial_state", "funnel.phi"},
         std::string("initial_state breaks the funnel precondition: |") + (e1 ? "e1" : "e2") +
             "(0)| = " + ShortText(e1 ? norms.e1_norm : norms.e2_norm) + " (needs < 1); phi(0) = " + ShortText(phi0) +
             ", e(0) = y(0) - y_ref(0) with the paper reference");
  }
}

// Reads a YAML document into a scenario, remembering each key's line for messages.
class Reader {
 public:
  using Handler = std::function<void(const YAML::Node& value, const std::string& path, const YAML::Mark& mark)>;
  struct Field {
    const char* key;
    Handler read;
  };

  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& message) const {
    if (mark.is_null()) throw std::invalid_argument(source_ + ": " + message);
    throw std::invalid_argument(source_ + ":" + std::to_string(mark.line + 1) + ": " + message);
  }

  // Fails on the line of the first of `paths` that the document names, else of the
  // nearest enclosing key it names, else without a line.
  [[noreturn]] void Fail(std::initializer_list<std::string> paths, const std::string& message) const {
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

  // A map of the `fields` (each optional; a null node is an empty map).
  void ReadMap(const YAML::Node& node, const std::string& path, const YAML::Mark& mark,
               const std::vector<Field>& fields) {
    std::string keys;
    for (const Field& f : fields) keys += (keys.empty() ? "" : ", ") + std::string(f.key);
    if (node.IsNull()) return;
    if (!node.IsMap()) {
      Fail(mark, (path.empty() ? std::string("the scenario") : path) + " is " + Describe(node) +
                     ", expected a map with keys " + keys);
    }
    std::map<std::string, YAML::Mark> seen;
    for (const auto& entry : node) {
      const YAML::Node& key = entry.first;
      const YAML::Mark key_mark = key.Mark();
      if (!key.IsScalar()) Fail(key_mark, "a key of " + (path.empty() ? "the scenario" : path) + " is not a string");
      const std::string full = Join(path, key.Scalar());
      const Field* field = nullptr;
      for (const Field& f : fields) {
        if (key.Scalar() == f.key) field = &f;
      }
      if (field == nullptr) Fail(key_mark, "unknown key '" + full + "'; expected one of " + keys);
      if (const auto it = seen.find(full); it != seen.end()) {
        Fail(key_mark,
             "duplicate key '" + full + "' (first given at line " + std::to_string(it->second.line + 1) + ")");
      }
      seen.emplace(full, key_mark);
      lines_[full] = key_mark;
      field->read(entry.second, full, key_mark);
    }
  }

  // The scalar's text; fails naming `expected` for anything else.
  const std::string& Scalar(const YAML::Node& node, const std::string& path, const YAML::Mark& mark,
                            const std::string& expected) const {
    if (node.IsNull()) Fail(mark, path + " has no value, expected " + expected);
    if (!node.IsScalar()) Fail(mark, path + " is " + Describe(node) + ", expected " + expected);
    return node.Scalar();
  }

  double Number(const YAML::Node& node, const std::string& path, const YAML::Mark& mark) const {
    const std::string& text = Scalar(node, path, mark, "a number");
    bool out_of_range = false;
    const std::optional<double> value = ParseDouble(text, &out_of_range);
    if (out_of_range) Fail(mark, path + " = '" + text + "' is beyond the range of a double");
    if (!value) Fail(mark, path + " = '" + text + "' is not a number");
    return *value;
  }

  Handler Number(double* out) {
    return [this, out](const YAML::Node& n, const std::string& p, const YAML::Mark& m) { *out = Number(n, p, m); };
  }

  Handler Bool(bool* out) {
    return [this, out](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      const std::string& text = Scalar(n, p, m, "true or false");
      if (!YAML::convert<bool>::decode(n, *out))
        Fail(m, p + " = '" + text + "' is not a boolean, expected true or false");
    };
  }

  Handler String(std::string* out) {
    return [this, out](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      *out = Scalar(n, p, m, "a string");
    };
  }

  template <int N>
  Handler Vector(Eigen::Matrix<double, N, 1>* out) {
    return [this, out](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      const std::string expected = "a sequence of " + std::to_string(N) + " numbers";
      if (n.IsNull()) Fail(m, p + " has no value, expected " + expected);
      if (!n.IsSequence()) Fail(m, p + " is " + Describe(n) + ", expected " + expected);
      if (n.size() != static_cast<std::size_t>(N)) {
        Fail(m, p + " has " + std::to_string(n.size()) + " entries, expected " + std::to_string(N));
      }
      for (int i = 0; i < N; ++i) {
        const YAML::Node element = n[i];
        // A missing element's mark points past it: use the key's line then.
        const YAML::Mark element_mark = element.IsNull() || element.Mark().is_null() ? m : element.Mark();
        const std::string element_path = p + "[" + std::to_string(i) + "]";
        lines_[element_path] = element_mark;
        (*out)[i] = Number(element, element_path, element_mark);
      }
    };
  }

 private:
  std::string source_;
  std::map<std::string, YAML::Mark> lines_;  // key path -> where the document names it
};

// `text` as a YAML scalar: plain if it is a word that reads back as that string,
// else double-quoted with escapes.
std::string YamlString(const std::string& text) {
  if (text == "paper") return text;
  std::string out = "\"";
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (byte < 0x20 || byte == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

template <int N>
std::string YamlVector(const Eigen::Matrix<double, N, 1>& v) {
  std::string out = "[";
  for (int i = 0; i < N; ++i) out += (i > 0 ? ", " : "") + YamlDouble(v[i]);
  return out + "]";
}

}  // namespace

DockingScenario ParseDockingScenario(const std::string& yaml, const std::string& source) {
  Reader reader(source);
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(yaml);
  } catch (const YAML::Exception& e) {
    reader.Fail(e.mark, "malformed YAML" +
                            (e.mark.is_null() ? std::string() : " at column " + std::to_string(e.mark.column + 1)) +
                            ": " + e.msg);
  }
  if (documents.size() > 1) {
    reader.Fail(documents[1].Mark(),
                "the scenario holds " + std::to_string(documents.size()) + " YAML documents, expected one");
  }

  DockingScenario s;
  if (!documents.empty()) {
    using F = Reader::Field;
    auto phi_type = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      const std::string& type = reader.Scalar(n, p, m, "constant or exponential");
      if (type == "constant") {
        s.funnel.kind = FunnelSpec::Kind::kConstant;
      } else if (type == "exponential") {
        s.funnel.kind = FunnelSpec::Kind::kExponential;
      } else {
        reader.Fail(m, p + " = '" + type + "' is not a valid type, expected constant or exponential");
      }
    };
    auto phi = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      reader.ReadMap(
          n, p, m,
          {F{"type", phi_type}, F{"value", reader.Number(&s.funnel.phi)}, F{"r0", reader.Number(&s.funnel.r0)},
           F{"r_inf", reader.Number(&s.funnel.r_inf)}, F{"c", reader.Number(&s.funnel.c)}});
    };
    auto funnel = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      reader.ReadMap(n, p, m, {F{"enabled", reader.Bool(&s.funnel_enabled)}, F{"phi", phi}});
    };
    bool filter_none = false;
    auto filter_kind = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      const std::string& kind = reader.Scalar(n, p, m, "dwell_time_funnel, funnel, cbf or none");
      if (kind == "dwell_time_funnel") s.safety_filter = SafetyFilterKind::kDwellTimeFunnel;
      else if (kind == "funnel") s.safety_filter = SafetyFilterKind::kFunnel;
      else if (kind == "cbf") s.safety_filter = SafetyFilterKind::kControlBarrier;
      else if (kind == "none") filter_none = true;
      else reader.Fail(m, p + " = '" + kind + "' is not a safety filter, expected dwell_time_funnel, funnel, cbf or none");
    };
    auto cbf = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      reader.ReadMap(n, p, m, {F{"k0", reader.Number(&s.cbf.k0)}, F{"k1", reader.Number(&s.cbf.k1)},
                               F{"margin", reader.Number(&s.cbf.margin)}});
    };
    auto safety_filter = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      reader.ReadMap(n, p, m, {F{"kind", filter_kind}, F{"cbf", cbf}});
    };
    auto activation = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      reader.ReadMap(n, p, m, {F{"lambda", reader.Number(&s.lambda)}, F{"dwell_time", reader.Number(&s.dwell_time)}});
    };
    auto policy = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      reader.ReadMap(n, p, m,
                     {F{"period", reader.Number(&s.policy_period)}, F{"action_lower", reader.Vector(&s.action_lower)},
                      F{"action_upper", reader.Vector(&s.action_upper)}});
    };
    auto scheme = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      const std::string& name = reader.Scalar(n, p, m, "one of cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5");
      try {
        s.integrator.integrator = ParseIntegratorScheme(name);
      } catch (const std::invalid_argument&) {
        reader.Fail(
            m, p + " = '" + name + "' is not a valid scheme, expected one of cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5");
      }
    };
    auto integrator = [&](const YAML::Node& n, const std::string& p, const YAML::Mark& m) {
      SimulatorConfig& c = s.integrator;
      reader.ReadMap(
          n, p, m,
          {F{"scheme", scheme}, F{"rtol", reader.Number(&c.rtol)}, F{"atol", reader.Number(&c.atol)},
           F{"max_step", reader.Number(&c.max_step)}, F{"min_step", reader.Number(&c.min_step)},
           F{"fixed_step", reader.Number(&c.fixed_step)}, F{"witness_tolerance", reader.Number(&c.witness_tolerance)}});
    };
    const YAML::Node& root = documents.front();
    reader.ReadMap(
        root, "", root.Mark(),
        {F{"funnel", funnel}, F{"safety_filter", safety_filter}, F{"activation", activation}, F{"policy", policy}, F{"horizon", reader.Number(&s.horizon)},
         F{"reference", reader.String(&s.reference)}, F{"initial_state", reader.Vector(&s.initial_state)},
         F{"integrator", integrator}, F{"log_period", reader.Number(&s.log_period)}});
    if (filter_none) {
      if (root["funnel"] && root["funnel"]["enabled"] && s.funnel_enabled) {
        reader.Fail({"safety_filter.kind", "funnel.enabled"},
                    "safety_filter.kind = none contradicts funnel.enabled = true (none means the unguarded loop)");
      }
      s.funnel_enabled = false;
    }
  }
  Check(s, [&reader](std::initializer_list<std::string> paths, const std::string& message) {
    reader.Fail(paths, message);
  });
  return s;
}

DockingScenario LoadDockingScenario(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw std::invalid_argument("cannot read scenario file '" + path + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot open scenario file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument("cannot read scenario file '" + path + "'");
  return ParseDockingScenario(text.str(), path);
}

std::string DockingScenarioToYaml(const DockingScenario& s) {
  const FunnelSpec& f = s.funnel;
  const SimulatorConfig& c = s.integrator;
  std::ostringstream out;
  out << "# safedock docking scenario. Every key is optional (left out: the seed paper's value).\n"
      << "funnel:  # funnel controller\n"
      << "  enabled: " << (s.funnel_enabled ? "true" : "false")
      << "  # true: funnel-guarded loop; false: pure RL, u = u_RL\n"
      << "  phi:  # funnel function: |e(t)| < 1/phi(t), e = y - y_ref (m, rad)\n"
      << "    type: " << (f.kind == FunnelSpec::Kind::kExponential ? "exponential" : "constant")
      << "  # constant: phi = value; exponential: 1/phi = (r0 - r_inf) exp(-c t) + r_inf\n"
      << "    value: " << YamlDouble(f.phi) << "  # constant: phi [1/(m, rad)], > 0 (the seed: 8/pi)\n"
      << "    r0: " << YamlDouble(f.r0) << "  # exponential: funnel radius at t = 0 [m, rad], >= r_inf\n"
      << "    r_inf: " << YamlDouble(f.r_inf) << "  # exponential: funnel radius as t -> inf [m, rad], > 0\n"
      << "    c: " << YamlDouble(f.c) << "  # exponential: decay rate of the radius [1/s], >= 0\n"
      << "safety_filter:  # what guards u_RL when funnel.enabled (docs/control.md)\n"
      << "  kind: " << (s.funnel_enabled ? SafetyFilterKindName(s.safety_filter) : "none")
      << "  # dwell_time_funnel (the seed's) | funnel (always on) | cbf (control barrier function) | none\n"
      << "  cbf:  # exponential CBF: h'' + k1 h' + k0 h >= 0 on h = 1 - phi^2 |e|^2\n"
      << "    k0: " << YamlDouble(s.cbf.k0) << "  # [1/s^2], > 0 (poles p1, p2: k0 = p1 p2)\n"
      << "    k1: " << YamlDouble(s.cbf.k1) << "  # [1/s], > 0 (k1 = p1 + p2)\n"
      << "    margin: " << YamlDouble(s.cbf.margin) << "  # keeps |e| <= (1 - margin)/phi, in [0, 1)\n"
      << "activation:  # dwell-time activation of the funnel controller\n"
      << "  lambda: " << YamlDouble(s.lambda) << "  # activation threshold on |e2|, in (0, 1)\n"
      << "  dwell_time: " << YamlDouble(s.dwell_time) << "  # dwell time t_d of the activation [s], > 0\n"
      << "policy:  # sampled RL policy\n"
      << "  period: " << YamlDouble(s.policy_period) << "  # sampling period Delta h of the RL policy [s], > 0\n"
      << "  action_lower: " << YamlVector(s.action_lower)
      << "  # lower bounds of u_RL: 6 body, 3 joint inputs (plant input units)\n"
      << "  action_upper: " << YamlVector(s.action_upper) << "  # upper bounds of u_RL, >= action_lower\n"
      << "horizon: " << YamlDouble(s.horizon) << "  # episode length T [s], > 0\n"
      << "reference: " << YamlString(s.reference) << "  # y_ref: paper (the seed's) or a planned reference file\n"
      << "initial_state: " << YamlVector(s.initial_state)
      << "  # q = (x, y, z [m], phi, theta, psi, theta1, psi1, theta2 [rad]), then qdot [m/s, rad/s]\n"
      << "integrator:  # integration method and tolerances\n"
      << "  scheme: " << to_string(c.integrator) << "  # cvode-bdf | cvode-adams | arkode-erk | rk4 | dopri5\n"
      << "  rtol: " << YamlDouble(c.rtol) << "  # relative tolerance (adaptive schemes), > 0\n"
      << "  atol: " << YamlDouble(c.atol) << "  # absolute tolerance (adaptive schemes), > 0\n"
      << "  max_step: " << YamlDouble(c.max_step) << "  # largest step [s] (adaptive schemes); 0 = no limit\n"
      << "  min_step: " << YamlDouble(c.min_step) << "  # smallest step [s] (adaptive schemes), >= 0\n"
      << "  fixed_step: " << YamlDouble(c.fixed_step) << "  # step of rk4 [s], > 0\n"
      << "  witness_tolerance: " << YamlDouble(c.witness_tolerance)
      << "  # width of rk4's bracket of a witness crossing [s], > 0\n"
      << "log_period: " << YamlDouble(s.log_period) << "  # trajectory CSV sample period [s], >= 0 (0: no trajectory log, for training)\n";
  return out.str();
}

const char* SafetyFilterKindName(SafetyFilterKind kind) {
  switch (kind) {
    case SafetyFilterKind::kDwellTimeFunnel: return "dwell_time_funnel";
    case SafetyFilterKind::kFunnel: return "funnel";
    case SafetyFilterKind::kControlBarrier: return "cbf";
  }
  return "?";
}

void ValidateDockingScenario(const DockingScenario& scenario) {
  Check(scenario, [](std::initializer_list<std::string>, const std::string& message) {
    throw std::invalid_argument("DockingScenario: " + message);
  });
}

}  // namespace safedock
