#include "safedock/diagrams/docking/docking_scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "safedock/common/format.h"
#include "safedock/common/internal/config_schema_yaml.h"
#include "safedock/common/internal/yaml_reader.h"
#include "safedock/diagrams/docking/no_safety_layer.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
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

constexpr const char* kSchemes = "one of cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5";

// The integrator schemes by name, in kSchemes' order.
using DockingScenarioSchemes = std::vector<std::pair<std::string, IntegratorScheme>>;
const DockingScenarioSchemes& SchemeNames() {
  static const DockingScenarioSchemes names = [] {
    DockingScenarioSchemes out;
    for (const IntegratorScheme scheme : {IntegratorScheme::kCvodeBdf, IntegratorScheme::kCvodeAdams,
                                          IntegratorScheme::kArkodeErk, IntegratorScheme::kRk4,
                                          IntegratorScheme::kDopri5}) {
      out.emplace_back(to_string(scheme), scheme);
    }
    return out;
  }();
  return names;
}

// Why the initial state breaks the funnel precondition against `reference` (named
// `name` in the message), or nothing if |e1(0)| < 1 and |e2(0)| < 1.
std::optional<std::string> FunnelPreconditionFailure(const DockingScenario& s, const Trajectory& reference,
                                                     const std::string& name) {
  const FunnelSpec& f = s.funnel;
  const double phi0 = FunnelFromSpec(f).phi(0.0);
  Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9), u(9);
  reference.Evaluate(0.0, y_ref, y_ref_dot, y_ref_ddot);
  const Eigen::VectorXd e = s.initial_state.head<9>() - y_ref;
  const Eigen::VectorXd e_dot = s.initial_state.tail<9>() - y_ref_dot;
  const FunnelController::ErrorNorms norms = FunnelController::Compute(phi0, e, e_dot, u);
  if (norms.inside()) return std::nullopt;
  // e2 is undefined once |e1| >= 1: report e1 then.
  const bool e1 = !(norms.e1_norm < 1.0);
  return std::string("initial_state breaks the funnel precondition: |") + (e1 ? "e1" : "e2") +
         "(0)| = " + FormatForMessage(e1 ? norms.e1_norm : norms.e2_norm) + " (needs < 1); phi(0) = " +
         FormatForMessage(phi0) + ", e(0) = y(0) - y_ref(0) with " + name;
}

}  // namespace

namespace {

using config::Bind;
using config::BindChoice;
using config::FieldRange;
using config::FieldTable;
using config::kInfinity;
using S = DockingScenario;

// The ranges of the scenario: positive, non-negative, each entry finite (all finite).
FieldRange Positive() { return FieldRange().Above(0).Below(kInfinity); }
FieldRange NonNegative() { return FieldRange().AtLeast(0).Below(kInfinity); }
FieldRange Finite() { return FieldRange().Above(-kInfinity).Below(kInfinity); }

// funnel.phi: the funnel function (its knots are read by hand).
void AddFunnelFields(FieldTable<S>& t) {
  t.push_back(BindChoice<S>(
      {.key = "funnel.phi.type",
       .doc = "constant: phi = value (the paper's); exponential: 1/phi = (r0 - r_inf) exp(-c t) + r_inf; profile: "
              "C2 through the knots funnel.phi.times and funnel.phi.values"},
      [](auto& s) -> auto& { return s.funnel.kind; },
      std::vector<std::pair<std::string, FunnelSpec::Kind>>{{"constant", FunnelSpec::Kind::kConstant},
                                                            {"exponential", FunnelSpec::Kind::kExponential},
                                                            {"profile", FunnelSpec::Kind::kProfile}}));
  t.push_back(Bind<S>({.key = "funnel.phi.value", .range = Positive(), .units = "1/(m, rad)",
                       .doc = "constant: phi, the funnel radius is 1/phi (the paper's: 8/pi)"},
                      [](auto& s) -> auto& { return s.funnel.phi; }));
  t.push_back(Bind<S>({.key = "funnel.phi.r0", .range = Positive(), .units = "m, rad",
                       .doc = "exponential: funnel radius at t = 0, >= r_inf"},
                      [](auto& s) -> auto& { return s.funnel.r0; }));
  t.push_back(Bind<S>({.key = "funnel.phi.r_inf", .range = Positive(), .units = "m, rad",
                       .doc = "exponential: funnel radius as t -> inf"},
                      [](auto& s) -> auto& { return s.funnel.r_inf; }));
  t.push_back(Bind<S>({.key = "funnel.phi.c", .range = NonNegative(), .units = "1/s",
                       .doc = "exponential: decay rate of the radius"},
                      [](auto& s) -> auto& { return s.funnel.c; }));
}

// The loop: activation, policy, episode, reference, initial state, log.
void AddLoopFields(FieldTable<S>& t) {
  t.push_back(Bind<S>({.key = "activation.lambda", .range = FieldRange().Above(0).Below(1),
                       .doc = "threshold on |e2| of the dwell-time activation (the paper's)"},
                      &S::lambda));
  t.push_back(Bind<S>({.key = "activation.dwell_time", .range = Positive(), .units = "s",
                       .doc = "dwell time t_d of the activation (the paper's)"},
                      &S::dwell_time));
  t.push_back(Bind<S>({.key = "policy.period", .range = Positive(), .units = "s",
                       .doc = "sampling period Delta h of the RL policy (the paper's)"},
                      &S::policy_period));
  t.push_back(Bind<S>({.key = "policy.action_lower", .range = Finite(), .units = "plant input units",
                       .doc = "lower bounds of u_RL: 6 body, 3 joint inputs (the paper's)"},
                      &S::action_lower));
  t.push_back(Bind<S>({.key = "policy.action_upper", .range = Finite(), .units = "plant input units",
                       .doc = "upper bounds of u_RL, each >= its action_lower (the paper's)"},
                      &S::action_upper));
  t.push_back(Bind<S>({.key = "horizon", .range = Positive(), .units = "s",
                       .doc = "episode length T, at most 1e7 policy periods (the paper's)"},
                      &S::horizon));
  t.push_back(Bind<S>({.key = "reference",
                       .doc = "y_ref: paper (the paper's) or a planned reference file (relative to this file)"},
                      &S::reference));
  t.push_back(Bind<S>({.key = "initial_state", .range = Finite(), .units = "m, rad, m/s, rad/s",
                       .doc = "q = (x, y, z, phi, theta, psi, theta1, psi1, theta2), then qdot; inside the funnel"},
                      &S::initial_state));
}

// integrator: the method and its tolerances.
void AddIntegratorFields(FieldTable<S>& t) {
  t.push_back(BindChoice<S>({.key = "integrator.scheme", .doc = "integration method (ours: dopri5)"},
                            [](auto& s) -> auto& { return s.integrator.integrator; }, SchemeNames()));
  const auto add = [&t](const char* key, FieldRange range, const char* units, const char* doc, auto access) {
    t.push_back(Bind<S>({.key = key, .range = range, .units = units, .doc = doc}, access));
  };
  add("integrator.rtol", Positive(), "", "relative tolerance (adaptive schemes)",
      [](auto& s) -> auto& { return s.integrator.rtol; });
  add("integrator.atol", Positive(), "", "absolute tolerance (adaptive schemes)",
      [](auto& s) -> auto& { return s.integrator.atol; });
  add("integrator.max_step", NonNegative(), "s", "largest step (adaptive schemes); 0: no limit",
      [](auto& s) -> auto& { return s.integrator.max_step; });
  add("integrator.min_step", NonNegative(), "s", "smallest step (adaptive schemes), <= max_step when max_step > 0",
      [](auto& s) -> auto& { return s.integrator.min_step; });
  add("integrator.fixed_step", Positive(), "s", "step of rk4",
      [](auto& s) -> auto& { return s.integrator.fixed_step; });
  add("integrator.witness_tolerance", Positive(), "s", "width of rk4's bracket of a witness crossing",
      [](auto& s) -> auto& { return s.integrator.witness_tolerance; });
  add("log_period", NonNegative(), "s", "trajectory CSV sample period; 0: no trajectory log (training)",
      &S::log_period);
}

// What stresses the loop: the plant's true parameters, saturation, measurement noise.
void AddPerturbationFields(FieldTable<S>& t) {
  const auto plant = [&t](const char* key, const char* units, const char* doc, double SatelliteParameters::*member) {
    t.push_back(Bind<S>({.key = std::string("plant.") + key, .range = Positive(), .units = units, .doc = doc},
                        [member](auto& s) -> auto& { return s.plant.*member; }));
  };
  plant("body_mass", "kg", "mass of the body (the paper's Table 1)", &SatelliteParameters::body_mass);
  plant("body_length", "m", "box edge along x_B", &SatelliteParameters::body_length);
  plant("body_width", "m", "box edge along y_B", &SatelliteParameters::body_width);
  plant("body_height", "m", "box edge along z_B", &SatelliteParameters::body_height);
  plant("link1_mass", "kg", "mass of link 1", &SatelliteParameters::link1_mass);
  plant("link2_mass", "kg", "mass of link 2", &SatelliteParameters::link2_mass);
  plant("link_radius", "m", "radius of both links", &SatelliteParameters::link_radius);
  plant("link1_length", "m", "length of link 1", &SatelliteParameters::link1_length);
  plant("link2_length", "m", "length of link 2", &SatelliteParameters::link2_length);
  t.push_back(Bind<S>({.key = "plant.shoulder", .range = Finite(), .units = "m",
                       .doc = "shoulder joint from the body's centre of mass, in B"},
                      [](auto& s) -> auto& { return s.plant.shoulder; }));
  t.push_back(Bind<S>({.key = "actuators.input_limit", .range = NonNegative(),
                       .doc = "0: unsaturated (the paper's); k > 0: each input clipped to k times its RL bound"},
                      &S::input_limit));
  t.push_back(Bind<S>({.key = "measurement_noise.y_sigma", .range = NonNegative(), .units = "m, rad",
                       .doc = "standard deviation of the noise on y (0: exact, the paper's)"},
                      [](auto& s) -> auto& { return s.measurement_noise.y_sigma; }));
  t.push_back(Bind<S>({.key = "measurement_noise.y_dot_sigma", .range = NonNegative(), .units = "m/s, rad/s",
                       .doc = "standard deviation of the noise on y_dot (0: exact, the paper's)"},
                      [](auto& s) -> auto& { return s.measurement_noise.y_dot_sigma; }));
  t.push_back(Bind<S>({.key = "measurement_noise.period", .range = Positive(), .units = "s",
                       .doc = "sensor period: each noise sample is held for it"},
                      [](auto& s) -> auto& { return s.measurement_noise.period; }));
}

FieldTable<S> MakeFields() {
  FieldTable<S> table;
  AddFunnelFields(table);
  AddLoopFields(table);
  AddIntegratorFields(table);
  AddPerturbationFields(table);
  return table;
}

// The fields of the funnel, first in the table: the safety_filter map follows them in the file.
std::size_t FunnelFieldCount() {
  static const std::size_t count = [] {
    std::size_t n = 0;
    while (DockingScenarioFields()[n].spec.key.rfind("funnel.", 0) == 0) ++n;
    return n;
  }();
  return count;
}

}  // namespace

const config::FieldTable<DockingScenario>& DockingScenarioFields() {
  static const FieldTable<DockingScenario> table = MakeFields();
  return table;
}

std::string DockingScenarioSettingsTable() { return config::FieldsMarkdownTable(DockingScenarioFields()); }

namespace {

// Turns a check's message into the exception: `paths` name the keys the message is
// about, most relevant first (the parser uses them to find a line).
using Reporter = std::function<void(std::initializer_list<std::string> paths, const std::string& message)>;

// The short name of a key path ("activation.lambda" -> "lambda").
std::string Leaf(const std::string& path) {
  return path.substr(path.rfind('.') + 1);
}

// Whether a field's own check applies: a funnel's parameters only for its type; r0
// only across fields (>= r_inf); names (choices) by the checks across fields.
bool Checked(const DockingScenario& s, const config::FieldSpec& spec) {
  if (spec.kind == config::FieldKind::kChoice || spec.kind == config::FieldKind::kString) return false;
  if (spec.key == "funnel.phi.value") return s.funnel.kind == FunnelSpec::Kind::kConstant;
  if (spec.key == "funnel.phi.r_inf" || spec.key == "funnel.phi.c") {
    return s.funnel.kind == FunnelSpec::Kind::kExponential;
  }
  return spec.key != "funnel.phi.r0";
}

// A field's range check: "key = value is out of range, expected 0 < leaf < inf" for a
// number, "key[i] = nan is not finite, expected N finite numbers" for a vector's entry.
void CheckField(const config::Field<DockingScenario>& field, const DockingScenario& s, const Reporter& fail) {
  config::FieldSpec named = field.spec;
  named.key = Leaf(field.spec.key);
  const std::string& key = field.spec.key;
  const config::FieldValue value = field.get(s);
  if (const double* x = std::get_if<double>(&value)) {
    if (config::CheckFieldNumber(named, *x)) {
      fail({key}, key + " = " + FormatDouble(*x) + " is out of range, expected " + config::DescribeRange(named));
    }
    return;
  }
  const std::vector<double>& v = std::get<std::vector<double>>(value);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (config::CheckFieldNumber(named, v[i])) {
      const std::string element = key + "[" + std::to_string(i) + "]";
      fail({element}, element + " = " + FormatDouble(v[i]) + " is not finite, expected " + std::to_string(v.size()) +
                          " finite numbers");
    }
  }
}

// The funnel's checks across fields, after the field `key`: a type with its
// parameters, r0 >= r_inf; and the safety filter's (its map follows the funnel).
void CheckFunnelAfter(const std::string& key, const DockingScenario& s, const Reporter& fail) {
  const FunnelSpec& f = s.funnel;
  if (key == "funnel.phi.type") {
    if (f.kind == FunnelSpec::Kind::kProfile && !f.profile) {
      fail({"funnel.phi.type"}, "funnel.phi.type = profile needs funnel.phi.times and funnel.phi.values");
    } else if (f.kind != FunnelSpec::Kind::kConstant && f.kind != FunnelSpec::Kind::kExponential &&
               f.kind != FunnelSpec::Kind::kProfile) {
      fail({"funnel.phi.type"}, "funnel.phi.type is not a valid type, expected constant, exponential or profile");
    }
  } else if (key == "funnel.phi.r_inf" && f.kind == FunnelSpec::Kind::kExponential) {
    if (!(f.r0 >= f.r_inf) || !std::isfinite(f.r0)) {
      fail({"funnel.phi.r0", "funnel.phi.r_inf"}, "funnel.phi.r0 = " + FormatDouble(f.r0) +
                                                      " is out of range, expected r_inf (" + FormatDouble(f.r_inf) +
                                                      ") <= r0 < inf");
    }
  } else if (key == "funnel.phi.c") {
    if (const auto error = SafetyFilterChoiceError(s.safety_filter)) fail({error->path}, error->message);
  }
}

// The checks across the loop's fields, after the field `key`.
void CheckLoopAfter(const std::string& key, const DockingScenario& s, const Reporter& fail) {
  if (key == "policy.action_upper") {
    for (int i = 0; i < 9; ++i) {
      if (s.action_lower[i] <= s.action_upper[i]) continue;
      const std::string index = "[" + std::to_string(i) + "]";
      fail({"policy.action_lower" + index, "policy.action_upper" + index},
           "policy.action_lower" + index + " = " + FormatDouble(s.action_lower[i]) + " is above policy.action_upper" +
               index + " = " + FormatDouble(s.action_upper[i]) + ", expected action_lower <= action_upper elementwise");
    }
  } else if (key == "horizon" && s.policy_period > 0.0 && !(s.horizon / s.policy_period <= kMaxPolicyStepsPerEpisode)) {
    fail({"horizon", "policy.period"},
         "horizon = " + FormatDouble(s.horizon) + " s is " + FormatForMessage(s.horizon / s.policy_period) +
             " policy periods of " + FormatDouble(s.policy_period) + " s, expected at most " +
             FormatForMessage(kMaxPolicyStepsPerEpisode) + " (horizon <= " +
             FormatForMessage(kMaxPolicyStepsPerEpisode * s.policy_period) + " s)");
  } else if (key == "reference" && s.reference.empty()) {
    fail({"reference"}, "reference is empty, expected 'paper' or the path of a reference file");
  } else if (key == "integrator.scheme") {
    const DockingScenarioSchemes& names = SchemeNames();
    if (std::none_of(names.begin(), names.end(), [&](const auto& n) { return n.second == s.integrator.integrator; })) {
      fail({"integrator.scheme"}, "integrator.scheme = " + std::to_string(static_cast<int>(s.integrator.integrator)) +
                                      " is not a valid scheme, expected " + kSchemes);
    }
  } else if (key == "integrator.min_step") {
    const SimulatorConfig& c = s.integrator;
    if (c.max_step > 0.0 && c.min_step > c.max_step) {
      fail({"integrator.min_step", "integrator.max_step"}, "integrator.min_step = " + FormatDouble(c.min_step) +
                                                               " is out of range, expected min_step <= max_step (" +
                                                               FormatDouble(c.max_step) + ") when max_step > 0");
    }
  }
}

// All value checks, shared by the parser (which adds lines) and ValidateDockingScenario:
// each field's range in table order, each check across fields after its last field.
void Check(const DockingScenario& s, const Reporter& fail) {
  for (const config::Field<DockingScenario>& field : DockingScenarioFields()) {
    if (Checked(s, field.spec)) CheckField(field, s, fail);
    CheckFunnelAfter(field.spec.key, s, fail);
    CheckLoopAfter(field.spec.key, s, fail);
  }
  // The funnel theorem's precondition: the error starts inside the funnel. It is
  // checked even with the funnel off (pure RL): the error would then start outside
  // the funnel too, a violation at t = 0. A planned reference file is checked when
  // it is loaded (MakeScenarioReference, through CheckFunnelPrecondition).
  if (s.reference != "paper") return;
  if (const auto message = FunnelPreconditionFailure(s, PaperReference(), "the paper reference")) {
    fail({"initial_state", "funnel.phi"}, *message);
  }
}

// `text` as a YAML scalar: plain if it is a word that reads back as that string,
// else double-quoted with escapes.
std::string YamlString(const std::string& text) {
  const bool word = !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  static const char* const kReserved[] = {"null", "true", "false", "yes", "no", "on", "off", "y", "n"};
  const bool reserved = std::any_of(std::begin(kReserved), std::end(kReserved), [&](const char* r) { return text == r; });
  if (word && !reserved && !(text[0] >= '0' && text[0] <= '9')) return text;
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

}  // namespace

namespace {

using internal::YamlMapReader;
using internal::YamlValue;

// A list of finite numbers (any length), failing at the element's line.
std::vector<double> ReadFiniteList(const YamlValue& v, const std::string& expected) {
  std::vector<double> out;
  for (const YamlValue& e : v.Elements(expected)) out.push_back(e.Number(internal::Finiteness::kFinite));
  return out;
}

// funnel.phi.times and .values: the profile's knots, checked by FunnelProfile (its
// message, at the line of the times).
void ReadProfile(YamlMapReader& r, FunnelSpec* f) {
  const auto times = r.Find("times");
  const auto values = r.Find("values");
  if (!times && !values) return;
  if (!times || !values) r.Fail("funnel.phi needs both times and values for a profile");
  try {
    f->profile = std::make_shared<const FunnelProfile>(ReadFiniteList(*times, "a list of knot times [s]"),
                                                       ReadFiniteList(*values, "a list of knot values phi"));
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("FunnelProfile", 0) != 0) throw;
    times->Fail(std::string("funnel.phi.times/values: ") + e.what());
  }
}

// One number of `entry`'s settings at `value`, refused at its line out of range.
double ReadSetting(const YamlValue& value, const SafetyFilterSetting& setting) {
  const double v = value.Number();
  if (!setting.Contains(v)) {
    value.Fail(value.path() + " = " + FormatDouble(v) + " is out of range, expected " + setting.RangeText());
  }
  return v;
}

// The settings map of `entry` (keys from its schema) read from `r` into `out`.
void ReadSettings(YamlMapReader& r, const SafetyLayerRegistry::Entry& entry, std::map<std::string, double>* out) {
  for (const SafetyFilterSetting& setting : entry.settings) {
    if (const auto value = r.Find(setting.key)) {
      if (out->count(setting.key) != 0) value->Fail(value->path() + " is given twice (as a setting and in a map)");
      (*out)[setting.key] = ReadSetting(*value, setting);
    }
  }
}

// safety_filter: {kind: NAME, settings of NAME...}. The format before the registry
// kept a filter's settings in a map named after it (`cbf: {k0: ...}`), written for
// every kind: such maps are still read and checked, and apply to their own kind.
void ReadSafetyFilter(YamlMapReader r, SafetyFilterChoice* choice) {
  const SafetyLayerRegistry& registry = SafetyLayerRegistry::Global();
  if (const auto kind = r.Find("kind")) {
    const std::string& name = kind->Scalar("a safety filter, " + registry.NamesText());
    if (registry.Find(name) == nullptr) {
      kind->Fail(kind->path() + " = '" + name + "' is not a registered safety filter, expected " +
                 registry.NamesText());
    }
    if (name != choice->kind) choice->settings.clear();
    choice->kind = name;
  }
  for (const std::string& name : registry.Names()) {
    const SafetyLayerRegistry::Entry& entry = registry.Get(name);
    if (entry.settings.empty() || !r.Has(name)) continue;
    YamlMapReader legacy = r.Map(name);
    std::map<std::string, double> values;
    ReadSettings(legacy, entry, &values);
    legacy.RefuseUnknownKeys();
    if (name == choice->kind) choice->settings.insert(values.begin(), values.end());
  }
  ReadSettings(r, registry.Get(choice->kind), &choice->settings);
  r.RefuseUnknownKeys();
}


// The scheme, read by hand for its message ("... is not a valid scheme, expected one of ...").
void ReadScheme(YamlMapReader& r, SimulatorConfig* c) {
  if (const auto scheme = r.Find("scheme")) {
    const std::string& name = scheme->Scalar(kSchemes);
    try {
      c->integrator = ParseIntegratorScheme(name);
    } catch (const std::invalid_argument&) {
      scheme->Fail(scheme->path() + " = '" + name + "' is not a valid scheme, expected " + kSchemes);
    }
  }
}

// Reads the fields [begin, end) of the table that the document has: types are checked
// at their lines, ranges later by Check (as for a programmatic scenario).
void ReadTableFields(internal::FieldReader& reader, std::size_t begin, std::size_t end, DockingScenario* s) {
  const FieldTable<DockingScenario>& table = DockingScenarioFields();
  for (std::size_t i = begin; i < end; ++i) {
    const config::Field<DockingScenario>& field = table[i];
    if (field.spec.key == "integrator.scheme") {
      ReadScheme(reader.Map("integrator"), &s->integrator);
      continue;
    }
    config::FieldSpec unchecked = field.spec;
    unchecked.range.lower.reset();
    unchecked.range.upper.reset();
    if (const auto value = reader.Read(unchecked)) field.set(*s, *value);
  }
}

// The scenario's keys, in the file's order: the funnel's fields (after `funnel.enabled`,
// the format before the filter registry: false is the unguarded loop) and knots, the
// safety filter, the rest of the table. Numbers may be non-finite here: Check()
// refuses them with their range.
void ReadScenario(internal::FieldReader& reader, DockingScenario* s) {
  const std::optional<YamlValue> enabled = reader.Map("funnel").Find("enabled");
  ReadTableFields(reader, 0, FunnelFieldCount(), s);
  ReadProfile(reader.Map("funnel.phi"), &s->funnel);
  ReadSafetyFilter(reader.Map("").Map("safety_filter"), &s->safety_filter);
  if (enabled && !enabled->Bool()) {
    s->safety_filter = FunnelSwitched(s->safety_filter, false);  // funnel.enabled: false, the unguarded loop
  } else if (enabled && !s->safety_filter.guarded()) {
    enabled->Fail("safety_filter.kind = " + s->safety_filter.kind + " contradicts funnel.enabled = true (" +
                  s->safety_filter.kind + " means the unguarded loop)");
  }
  ReadTableFields(reader, FunnelFieldCount(), DockingScenarioFields().size(), s);
}

}  // namespace

DockingScenario ParseDockingScenario(const std::string& yaml, const std::string& source) {
  internal::YamlDocument document(source, "the scenario");
  internal::YamlMapReader root = document.Root(yaml);
  internal::FieldReader reader(&root);
  DockingScenario s;
  ReadScenario(reader, &s);
  reader.RefuseUnknownKeys();
  Check(s, [&document](std::initializer_list<std::string> paths, const std::string& message) {
    document.Fail(paths, message);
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
  DockingScenario s = ParseDockingScenario(text.str(), path);
  // A reference file named relative to the scenario file: the scenario then works from
  // any working directory (safedock plan writes REF.scenario.yaml beside REF.yaml).
  const std::filesystem::path reference(s.reference);
  if (s.reference != "paper" && reference.is_relative()) {
    s.reference = std::filesystem::absolute(std::filesystem::path(path).parent_path() / reference)
                      .lexically_normal()
                      .string();
  }
  return s;
}

namespace {

// A number list in shortest round-trip form.
std::string YamlList(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + FormatYamlDouble(v[i]);
  return out + "]";
}

// The profile's knots (only when there is one: the paper's scenario prints without them).
std::string ProfileYaml(const FunnelSpec& f) {
  if (!f.profile) return "";
  return "    times: " + YamlList(f.profile->times()) + "  # profile: knot times [s], increasing\n" +
         "    values: " + YamlList(f.profile->phis()) + "  # profile: phi at the knots [1/(m, rad)], > 0\n";
}

// The safety_filter map: the kind and its resolved settings with their docs (an
// unregistered kind: the settings as given).
std::string SafetyFilterYaml(const SafetyFilterChoice& choice) {
  const SafetyLayerRegistry& registry = SafetyLayerRegistry::Global();
  std::string out = "safety_filter:  # what guards u_RL (docs/control.md)\n  kind: " + YamlString(choice.kind) +
                    "  # " + registry.NamesText() + " (the paper's: the default)\n";
  const SafetyLayerRegistry::Entry* entry = registry.Find(choice.kind);
  if (entry == nullptr) {
    for (const auto& [key, value] : choice.settings) out += "  " + key + ": " + FormatYamlDouble(value) + "\n";
    return out;
  }
  const SafetyFilterValues values(entry->settings, choice.settings);
  for (std::size_t i = 0; i < entry->settings.size(); ++i) {
    const SafetyFilterSetting& setting = entry->settings[i];
    out += "  " + setting.key + ": " + FormatYamlDouble(values.entries()[i].second) + "  # " +
           (setting.units.empty() ? "" : "[" + setting.units + "], ") + setting.RangeText() + ": " + setting.doc +
           "\n";
  }
  return out;
}

// The comments of the nested maps' lines.
const std::map<std::string, std::string>& MapComments() {
  static const std::map<std::string, std::string> comments = {
      {"funnel", "the prescribed funnel (and the funnel controller's)"},
      {"funnel.phi", "funnel function: |e(t)| < 1/phi(t), e = y - y_ref (m, rad)"},
      {"activation", "dwell-time activation of the funnel controller"},
      {"policy", "sampled RL policy"},
      {"integrator", "integration method and tolerances"},
      {"plant", "the simulated plant (docs/model.md); the controllers' models keep the paper's values"},
      {"actuators", "the plant input as the actuators deliver it"},
      {"measurement_noise", "Gaussian, held for a sensor period, on what the filter and the policy read"}};
  return comments;
}

}  // namespace

std::string DockingScenarioToYaml(const DockingScenario& s) {
  const FieldTable<DockingScenario>& table = DockingScenarioFields();
  const std::vector<config::FieldSpec> specs = config::Specs(table);
  const std::vector<config::FieldValue> values = config::Values(table, s);
  const auto funnel = static_cast<std::ptrdiff_t>(FunnelFieldCount());
  const config::YamlLayout layout{.map_comments = MapComments(), .align_comments = false};
  const std::string funnel_yaml = config::WriteYamlFields(
      {specs.begin(), specs.begin() + funnel}, {values.begin(), values.begin() + funnel},
      {"safedock docking scenario. Every key is optional (left out: the paper's value)."}, layout);
  return funnel_yaml + ProfileYaml(s.funnel) + SafetyFilterYaml(s.safety_filter) +
         config::WriteYamlFields({specs.begin() + funnel, specs.end()}, {values.begin() + funnel, values.end()}, {},
                                 layout);
}

void ValidateDockingScenario(const DockingScenario& scenario) {
  Check(scenario, [](std::initializer_list<std::string>, const std::string& message) {
    throw std::invalid_argument("DockingScenario: " + message);
  });
}

FunnelFunction FunnelFromSpec(const FunnelSpec& f) {
  switch (f.kind) {
    case FunnelSpec::Kind::kConstant: return FunnelFunction::Constant(f.phi);
    case FunnelSpec::Kind::kExponential: return FunnelFunction::ExponentiallyShrinking(f.r0, f.r_inf, f.c);
    case FunnelSpec::Kind::kProfile:
      if (!f.profile) throw std::invalid_argument("funnel.phi.type = profile without times and values");
      return FunnelFunction::Profile(f.profile);
  }
  throw std::invalid_argument("funnel.phi.type is not a valid type");
}

void CheckFunnelPrecondition(const DockingScenario& scenario, const Trajectory& reference) {
  const std::string name = scenario.reference == "paper" ? "the paper reference"
                                                         : "the reference file '" + scenario.reference + "'";
  if (const auto message = FunnelPreconditionFailure(scenario, reference, name)) {
    throw std::invalid_argument("DockingScenario: " + *message);
  }
}

}  // namespace safedock
