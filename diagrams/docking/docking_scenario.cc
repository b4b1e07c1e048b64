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

// Turns a check's message into the exception: `paths` name the keys the message is
// about, most relevant first (the parser uses them to find a line).
using Reporter = std::function<void(std::initializer_list<std::string> paths, const std::string& message)>;

// Checks one value; `condition` is the expected range, as in "0 < lambda < 1".
void Require(bool ok, double value, const std::string& path, const std::string& condition, const Reporter& fail) {
  if (!ok) fail({path}, path + " = " + FormatDouble(value) + " is out of range, expected " + condition);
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
           element + " = " + FormatDouble(v[i]) + " is not finite, expected " + std::to_string(N) + " finite numbers");
    }
  }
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

// The plant's parameters, the actuator limit and the measurement noise.
void CheckPerturbations(const DockingScenario& s, const Reporter& fail) {
  const SatelliteParameters& p = s.plant;
  for (const auto& [value, key] : {std::pair{p.body_mass, "body_mass"}, {p.body_length, "body_length"},
                                   {p.body_width, "body_width"}, {p.body_height, "body_height"},
                                   {p.link1_mass, "link1_mass"}, {p.link2_mass, "link2_mass"},
                                   {p.link_radius, "link_radius"}, {p.link1_length, "link1_length"},
                                   {p.link2_length, "link2_length"}}) {
    RequirePositive(value, std::string("plant.") + key, fail);
  }
  RequireFinite(Eigen::Matrix<double, 3, 1>(p.shoulder), "plant.shoulder", fail);
  RequireNonNegative(s.input_limit, "actuators.input_limit", fail);
  RequireNonNegative(s.measurement_noise.y_sigma, "measurement_noise.y_sigma", fail);
  RequireNonNegative(s.measurement_noise.y_dot_sigma, "measurement_noise.y_dot_sigma", fail);
  RequirePositive(s.measurement_noise.period, "measurement_noise.period", fail);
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
      fail({"funnel.phi.r0", "funnel.phi.r_inf"}, "funnel.phi.r0 = " + FormatDouble(f.r0) +
                                                      " is out of range, expected r_inf (" + FormatDouble(f.r_inf) +
                                                      ") <= r0 < inf");
    }
    RequireNonNegative(f.c, "funnel.phi.c", fail);
  } else if (f.kind == FunnelSpec::Kind::kProfile) {
    if (!f.profile) fail({"funnel.phi.type"}, "funnel.phi.type = profile needs funnel.phi.times and funnel.phi.values");
  } else {
    fail({"funnel.phi.type"}, "funnel.phi.type is not a valid type, expected constant, exponential or profile");
  }

  if (const auto error = SafetyFilterChoiceError(s.safety_filter)) fail({error->path}, error->message);
  Require(s.lambda > 0.0 && s.lambda < 1.0, s.lambda, "activation.lambda", "0 < lambda < 1", fail);
  RequirePositive(s.dwell_time, "activation.dwell_time", fail);

  RequirePositive(s.policy_period, "policy.period", fail);
  RequireFinite(s.action_lower, "policy.action_lower", fail);
  RequireFinite(s.action_upper, "policy.action_upper", fail);
  for (int i = 0; i < 9; ++i) {
    if (!(s.action_lower[i] <= s.action_upper[i])) {
      const std::string index = "[" + std::to_string(i) + "]";
      fail({"policy.action_lower" + index, "policy.action_upper" + index},
           "policy.action_lower" + index + " = " + FormatDouble(s.action_lower[i]) + " is above policy.action_upper" +
               index + " = " + FormatDouble(s.action_upper[i]) + ", expected action_lower <= action_upper elementwise");
    }
  }

  RequirePositive(s.horizon, "horizon", fail);
  if (s.policy_period > 0.0 && !(s.horizon / s.policy_period <= kMaxPolicyStepsPerEpisode)) {
    fail({"horizon", "policy.period"},
         "horizon = " + FormatDouble(s.horizon) + " s is " + FormatForMessage(s.horizon / s.policy_period) +
             " policy periods of " + FormatDouble(s.policy_period) + " s, expected at most " +
             FormatForMessage(kMaxPolicyStepsPerEpisode) + " (horizon <= " +
             FormatForMessage(kMaxPolicyStepsPerEpisode * s.policy_period) + " s)");
  }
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
    fail({"integrator.min_step", "integrator.max_step"}, "integrator.min_step = " + FormatDouble(c.min_step) +
                                                             " is out of range, expected min_step <= max_step (" +
                                                             FormatDouble(c.max_step) + ") when max_step > 0");
  }
  RequirePositive(c.fixed_step, "integrator.fixed_step", fail);
  RequirePositive(c.witness_tolerance, "integrator.witness_tolerance", fail);

  RequireNonNegative(s.log_period, "log_period", fail);  // 0: no trajectory log
  CheckPerturbations(s, fail);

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

template <int N>
std::string YamlVector(const Eigen::Matrix<double, N, 1>& v) {
  std::string out = "[";
  for (int i = 0; i < N; ++i) out += (i > 0 ? ", " : "") + FormatYamlDouble(v[i]);
  return out + "]";
}

}  // namespace

namespace {

using internal::YamlMapReader;
using internal::YamlValue;

constexpr const char* kSchemes = "one of cvode-bdf, cvode-adams, arkode-erk, rk4, dopri5";

// Each Read* reads one map of the scenario into `s`: the keys it names, in the
// order messages list them. Keys left out keep their values.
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

void ReadPhi(YamlMapReader r, FunnelSpec* f) {
  if (const auto type = r.Find("type")) {
    f->kind = type->Choice<FunnelSpec::Kind>({{"constant", FunnelSpec::Kind::kConstant},
                                              {"exponential", FunnelSpec::Kind::kExponential},
                                              {"profile", FunnelSpec::Kind::kProfile}},
                                             "type", "constant, exponential or profile");
  }
  f->phi = r.Optional("value", f->phi);
  f->r0 = r.Optional("r0", f->r0);
  f->r_inf = r.Optional("r_inf", f->r_inf);
  f->c = r.Optional("c", f->c);
  ReadProfile(r, f);
  r.RefuseUnknownKeys();
}

// `funnel.enabled` (the format before the filter registry, still read): false is
// the unguarded loop. Returns the value if given.
std::optional<YamlValue> ReadFunnel(YamlMapReader r, DockingScenario* s) {
  std::optional<YamlValue> enabled = r.Find("enabled");
  ReadPhi(r.Map("phi"), &s->funnel);
  r.RefuseUnknownKeys();
  return enabled;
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

void ReadActivation(YamlMapReader r, DockingScenario* s) {
  s->lambda = r.Optional("lambda", s->lambda);
  s->dwell_time = r.Optional("dwell_time", s->dwell_time);
  r.RefuseUnknownKeys();
}

void ReadPolicy(YamlMapReader r, DockingScenario* s) {
  s->policy_period = r.Optional("period", s->policy_period);
  r.OptionalNumbers("action_lower", &s->action_lower);
  r.OptionalNumbers("action_upper", &s->action_upper);
  r.RefuseUnknownKeys();
}

void ReadIntegrator(YamlMapReader r, SimulatorConfig* c) {
  if (const auto scheme = r.Find("scheme")) {
    const std::string& name = scheme->Scalar(kSchemes);
    try {
      c->integrator = ParseIntegratorScheme(name);
    } catch (const std::invalid_argument&) {
      scheme->Fail(scheme->path() + " = '" + name + "' is not a valid scheme, expected " + kSchemes);
    }
  }
  c->rtol = r.Optional("rtol", c->rtol);
  c->atol = r.Optional("atol", c->atol);
  c->max_step = r.Optional("max_step", c->max_step);
  c->min_step = r.Optional("min_step", c->min_step);
  c->fixed_step = r.Optional("fixed_step", c->fixed_step);
  c->witness_tolerance = r.Optional("witness_tolerance", c->witness_tolerance);
  r.RefuseUnknownKeys();
}

void ReadPlant(YamlMapReader r, SatelliteParameters* p) {
  p->body_mass = r.Optional("body_mass", p->body_mass);
  p->body_length = r.Optional("body_length", p->body_length);
  p->body_width = r.Optional("body_width", p->body_width);
  p->body_height = r.Optional("body_height", p->body_height);
  p->link1_mass = r.Optional("link1_mass", p->link1_mass);
  p->link2_mass = r.Optional("link2_mass", p->link2_mass);
  p->link_radius = r.Optional("link_radius", p->link_radius);
  p->link1_length = r.Optional("link1_length", p->link1_length);
  p->link2_length = r.Optional("link2_length", p->link2_length);
  r.OptionalNumbers("shoulder", &p->shoulder);
  r.RefuseUnknownKeys();
}

void ReadActuators(YamlMapReader r, DockingScenario* s) {
  s->input_limit = r.Optional("input_limit", s->input_limit);
  r.RefuseUnknownKeys();
}

void ReadMeasurementNoise(YamlMapReader r, MeasurementNoise* n) {
  n->y_sigma = r.Optional("y_sigma", n->y_sigma);
  n->y_dot_sigma = r.Optional("y_dot_sigma", n->y_dot_sigma);
  n->period = r.Optional("period", n->period);
  r.RefuseUnknownKeys();
}

// The scenario's top-level keys. Numbers may be non-finite here: Check() refuses
// them with their range.
void ReadScenario(YamlMapReader r, DockingScenario* s) {
  const std::optional<YamlValue> enabled = ReadFunnel(r.Map("funnel"), s);
  ReadSafetyFilter(r.Map("safety_filter"), &s->safety_filter);
  if (enabled && !enabled->Bool()) {
    s->safety_filter = FunnelSwitched(s->safety_filter, false);  // funnel.enabled: false, the unguarded loop
  } else if (enabled && !s->safety_filter.guarded()) {
    enabled->Fail("safety_filter.kind = " + s->safety_filter.kind + " contradicts funnel.enabled = true (" +
                  s->safety_filter.kind + " means the unguarded loop)");
  }
  ReadActivation(r.Map("activation"), s);
  ReadPolicy(r.Map("policy"), s);
  s->horizon = r.Optional("horizon", s->horizon);
  s->reference = r.Optional("reference", s->reference);
  r.OptionalNumbers("initial_state", &s->initial_state);
  ReadIntegrator(r.Map("integrator"), &s->integrator);
  s->log_period = r.Optional("log_period", s->log_period);
  ReadPlant(r.Map("plant"), &s->plant);
  ReadActuators(r.Map("actuators"), s);
  ReadMeasurementNoise(r.Map("measurement_noise"), &s->measurement_noise);
  r.RefuseUnknownKeys();
}

}  // namespace

DockingScenario ParseDockingScenario(const std::string& yaml, const std::string& source) {
  internal::YamlDocument document(source, "the scenario");
  DockingScenario s;
  ReadScenario(document.Root(yaml), &s);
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

// The keys that stress the loop: the plant's true parameters, saturation, noise.
void PerturbationsToYaml(const DockingScenario& s, std::ostringstream& out) {
  const SatelliteParameters& p = s.plant;
  const MeasurementNoise& n = s.measurement_noise;
  out << "plant:  # the simulated plant (docs/model.md); the controllers' models keep the seed's values\n"
      << "  body_mass: " << FormatYamlDouble(p.body_mass) << "  # [kg], > 0\n"
      << "  body_length: " << FormatYamlDouble(p.body_length) << "  # box edge along x_B [m], > 0\n"
      << "  body_width: " << FormatYamlDouble(p.body_width) << "  # box edge along y_B [m], > 0\n"
      << "  body_height: " << FormatYamlDouble(p.body_height) << "  # box edge along z_B [m], > 0\n"
      << "  link1_mass: " << FormatYamlDouble(p.link1_mass) << "  # [kg], > 0\n"
      << "  link2_mass: " << FormatYamlDouble(p.link2_mass) << "  # [kg], > 0\n"
      << "  link_radius: " << FormatYamlDouble(p.link_radius) << "  # both links [m], > 0\n"
      << "  link1_length: " << FormatYamlDouble(p.link1_length) << "  # [m], > 0\n"
      << "  link2_length: " << FormatYamlDouble(p.link2_length) << "  # [m], > 0\n"
      << "  shoulder: " << YamlVector(Eigen::Matrix<double, 3, 1>(p.shoulder))
      << "  # shoulder joint from the body's centre of mass, in B [m]\n"
      << "actuators:  # the plant input as the actuators deliver it\n"
      << "  input_limit: " << FormatYamlDouble(s.input_limit)
      << "  # 0: unsaturated (the seed's); k > 0: each input clipped to k times its RL bound\n"
      << "measurement_noise:  # Gaussian, held for a sensor period, on what the filter and the policy read\n"
      << "  y_sigma: " << FormatYamlDouble(n.y_sigma) << "  # on y [m, rad], >= 0 (0: exact)\n"
      << "  y_dot_sigma: " << FormatYamlDouble(n.y_dot_sigma) << "  # on y_dot [m/s, rad/s], >= 0\n"
      << "  period: " << FormatYamlDouble(n.period) << "  # sensor period [s], > 0\n";
}

const char* FunnelKindName(FunnelSpec::Kind kind) {
  switch (kind) {
    case FunnelSpec::Kind::kConstant: return "constant";
    case FunnelSpec::Kind::kExponential: return "exponential";
    case FunnelSpec::Kind::kProfile: return "profile";
  }
  return "constant";
}

// A number list in shortest round-trip form.
std::string YamlList(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + FormatYamlDouble(v[i]);
  return out + "]";
}

// The profile's knots (only when there is one: the seed's scenario prints as before).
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

}  // namespace

std::string DockingScenarioToYaml(const DockingScenario& s) {
  const FunnelSpec& f = s.funnel;
  const SimulatorConfig& c = s.integrator;
  std::ostringstream out;
  out << "# safedock docking scenario. Every key is optional (left out: the seed paper's value).\n"
      << "funnel:  # the prescribed funnel (and the funnel controller's)\n"
      << "  phi:  # funnel function: |e(t)| < 1/phi(t), e = y - y_ref (m, rad)\n"
      << "    type: " << FunnelKindName(f.kind)
      << "  # constant: phi = value; exponential: 1/phi = (r0 - r_inf) exp(-c t) + r_inf; profile: C2 through knots\n"
      << "    value: " << FormatYamlDouble(f.phi) << "  # constant: phi [1/(m, rad)], > 0 (the seed: 8/pi)\n"
      << "    r0: " << FormatYamlDouble(f.r0) << "  # exponential: funnel radius at t = 0 [m, rad], >= r_inf\n"
      << "    r_inf: " << FormatYamlDouble(f.r_inf) << "  # exponential: funnel radius as t -> inf [m, rad], > 0\n"
      << "    c: " << FormatYamlDouble(f.c) << "  # exponential: decay rate of the radius [1/s], >= 0\n"
      << ProfileYaml(f)
      << SafetyFilterYaml(s.safety_filter)
      << "activation:  # dwell-time activation of the funnel controller\n"
      << "  lambda: " << FormatYamlDouble(s.lambda) << "  # activation threshold on |e2|, in (0, 1)\n"
      << "  dwell_time: " << FormatYamlDouble(s.dwell_time) << "  # dwell time t_d of the activation [s], > 0\n"
      << "policy:  # sampled RL policy\n"
      << "  period: " << FormatYamlDouble(s.policy_period) << "  # sampling period Delta h of the RL policy [s], > 0\n"
      << "  action_lower: " << YamlVector(s.action_lower)
      << "  # lower bounds of u_RL: 6 body, 3 joint inputs (plant input units)\n"
      << "  action_upper: " << YamlVector(s.action_upper) << "  # upper bounds of u_RL, >= action_lower\n"
      << "horizon: " << FormatYamlDouble(s.horizon) << "  # episode length T [s], > 0\n"
      << "reference: " << YamlString(s.reference) << "  # y_ref: paper (the seed's) or a planned reference file (relative to this file)\n"
      << "initial_state: " << YamlVector(s.initial_state)
      << "  # q = (x, y, z [m], phi, theta, psi, theta1, psi1, theta2 [rad]), then qdot [m/s, rad/s]\n"
      << "integrator:  # integration method and tolerances\n"
      << "  scheme: " << to_string(c.integrator) << "  # cvode-bdf | cvode-adams | arkode-erk | rk4 | dopri5\n"
      << "  rtol: " << FormatYamlDouble(c.rtol) << "  # relative tolerance (adaptive schemes), > 0\n"
      << "  atol: " << FormatYamlDouble(c.atol) << "  # absolute tolerance (adaptive schemes), > 0\n"
      << "  max_step: " << FormatYamlDouble(c.max_step) << "  # largest step [s] (adaptive schemes); 0 = no limit\n"
      << "  min_step: " << FormatYamlDouble(c.min_step) << "  # smallest step [s] (adaptive schemes), >= 0\n"
      << "  fixed_step: " << FormatYamlDouble(c.fixed_step) << "  # step of rk4 [s], > 0\n"
      << "  witness_tolerance: " << FormatYamlDouble(c.witness_tolerance)
      << "  # width of rk4's bracket of a witness crossing [s], > 0\n"
      << "log_period: " << FormatYamlDouble(s.log_period) << "  # trajectory CSV sample period [s], >= 0 (0: no trajectory log, for training)\n";
  PerturbationsToYaml(s, out);
  return out.str();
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
