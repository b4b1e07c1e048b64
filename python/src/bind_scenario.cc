// DockingScenario and DockingTrainingConfig in Python: the library's YAML readers and
// writers, and every key of their field tables as a property (the safety filter and a
// profile funnel's knots through their own properties or the YAML text).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "config_fields.h"
#include "numpy_conversions.h"
#include "safedock/common/atomic_file.h"
#include "safedock/diagrams/docking/docking_scenario.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/learning/docking/docking_training_config.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

using rl::DockingTrainingConfig;

// The registered filter `name` (ValueError listing the registered ones otherwise).
std::string CheckedFilterName(const std::string& name) {
  SafetyLayerRegistry::Global().Get(name);
  return name;
}

// A property of a fixed-size vector field (reached by `access`), a numpy array, set
// from any array-like of that size (ToFiniteVector's messages).
template <int N, class Access>
void DefVectorField(py::class_<DockingScenario>& c, const char* name, Access access, const std::string& doc) {
  c.def_property(
      name, [access](const DockingScenario& s) { return ToArray(Eigen::Matrix<double, N, 1>(access(s))); },
      [access, name](DockingScenario& s, py::handle value) {
        access(s) = ToFiniteVector(value, N, std::string("DockingScenario.") + name);
      },
      doc.c_str());
}

// The Python names of the scenario's keys that are not the key with '_' for '.'.
const std::map<std::string, std::string>& ScenarioRenames() {
  static const std::map<std::string, std::string> renames = {
      {"activation.lambda", "lambda_"},        {"activation.dwell_time", "dwell_time"},
      {"policy.action_lower", "action_lower"}, {"policy.action_upper", "action_upper"},
      {"integrator.scheme", "integrator"},     {"actuators.input_limit", "input_limit"}};
  return renames;
}

// The docstring of the table's field `key`.
std::string ScenarioFieldDoc(const std::string& key) {
  return FieldDocstring(config::FindField(DockingScenarioFields(), key)->spec);
}

// The table's vectors: numpy arrays, checked finite when set.
void BindScenarioVectors(py::class_<DockingScenario>& c) {
  DefVectorField<9>(c, "action_lower", [](auto& s) -> auto& { return s.action_lower; },
                    ScenarioFieldDoc("policy.action_lower"));
  DefVectorField<9>(c, "action_upper", [](auto& s) -> auto& { return s.action_upper; },
                    ScenarioFieldDoc("policy.action_upper"));
  DefVectorField<18>(c, "initial_state", [](auto& s) -> auto& { return s.initial_state; },
                     ScenarioFieldDoc("initial_state"));
  DefVectorField<3>(c, "plant_shoulder", [](auto& s) -> auto& { return s.plant.shoulder; },
                    ScenarioFieldDoc("plant.shoulder"));
  // Every other key of the table: set values are range-checked by validate(), as when the scenario is used.
  DefFieldProperties(c, DockingScenarioFields(), ScenarioRenames(), "DockingScenario",
                     {"policy.action_lower", "policy.action_upper", "initial_state", "plant.shoulder"},
                     /*check_ranges=*/false);
}

void BindScenarioFields(py::class_<DockingScenario>& c) {
  c.def_property(
      "funnel_enabled", [](const DockingScenario& s) { return s.safety_filter.guarded(); },
      [](DockingScenario& s, bool on) { s.safety_filter = FunnelSwitched(s.safety_filter, on); },
      "Whether a safety filter guards the learner's input (an alias of safety_filter: False sets it to the "
      "unguarded one, True to the paper's unless a guarding filter is set).");
  c.def_property(
      "safety_filter", [](const DockingScenario& s) { return s.safety_filter.kind; },
      [](DockingScenario& s, const std::string& name) {
        if (name != s.safety_filter.kind) s.safety_filter = SafetyFilterChoice(CheckedFilterName(name));
      },
      "The safety filter, by its registered name (safedock.safety_filters()); setting another resets its settings.");
  c.def_property(
      "safety_filter_settings",
      [](const DockingScenario& s) {
        py::dict d;
        const SafetyFilterValues values = ResolveSafetyFilterSettings(s.safety_filter);
        for (const auto& [key, value] : values.entries()) d[py::str(key)] = value;
        return d;
      },
      [](DockingScenario& s, const std::map<std::string, double>& settings) {
        SafetyFilterChoice choice(s.safety_filter.kind);
        choice.settings = settings;
        ResolveSafetyFilterSettings(choice);  // ValueError naming the key and its range
        s.safety_filter = choice;
      },
      "The filter's settings, every key of its schema (set: a dict of the keys to change from the defaults).");
  c.def_property(
      "funnel_phi", [](const DockingScenario& s) { return s.funnel.phi; },
      [](DockingScenario& s, double phi) {
        s.funnel.kind = FunnelSpec::Kind::kConstant;
        s.funnel.phi = phi;
      },
      "phi of a constant funnel [1/rad] (radius 1/phi); setting it makes the funnel constant "
      "(funnel_phi_value leaves the type alone).");
  BindScenarioVectors(c);
}

// The registered safety filters, each with its settings' schema.
py::list SafetyFilters() {
  py::list out;
  const SafetyLayerRegistry& registry = SafetyLayerRegistry::Global();
  for (const std::string& name : registry.Names()) {
    const SafetyLayerRegistry::Entry& e = registry.Get(name);
    py::list settings;
    for (const SafetyFilterSetting& s : e.settings) {
      py::dict d;
      d["key"] = s.key;
      d["default"] = s.default_value;
      d["range"] = s.RangeText();
      d["units"] = s.units;
      d["doc"] = s.doc;
      settings.append(d);
    }
    py::dict d;
    d["name"] = e.name;
    d["summary"] = e.summary;
    d["settings"] = settings;
    out.append(d);
  }
  return out;
}

void BindDockingScenario(py::module_& m) {
  m.def("safety_filters", &SafetyFilters,
        "The registered safety filters (SafetyLayerRegistry): a list of dicts with name, summary and settings "
        "(key, default, range, units, doc).");
  py::class_<DockingScenario> c(m, "DockingScenario",
                                "One run of the guarded docking loop (diagrams/docking/docking_scenario.h). The default "
                                "is the paper's scenario. Fields are checked when the scenario is used "
                                "(validate() checks them at once).");
  c.def(py::init<>(), "The paper's scenario.");
  BindScenarioFields(c);
  c.def("to_yaml", &DockingScenarioToYaml, "The scenario as commented YAML (from_yaml reads it back identically).");
  c.def_static("from_yaml", &ParseDockingScenario, py::arg("text"), py::arg("source") = "<scenario>",
               "Reads a scenario from YAML text; missing keys keep the defaults. Raises ValueError "
               "'<source>:<line>: ...' for bad keys or values.");
  c.def_static("load", &LoadDockingScenario, py::arg("path"), "Reads a scenario file (as from_yaml).");
  c.def(
      "save", [](const DockingScenario& s, const std::string& path) { WriteFileAtomically(path, DockingScenarioToYaml(s)); },
      py::arg("path"), "Writes the scenario's YAML to `path` (atomically).");
  c.def("validate", &ValidateDockingScenario, "Raises ValueError naming the field for an out-of-range value.");
  c.def("copy", [](const DockingScenario& s) { return DockingScenario(s); }, "An independent copy.");
  c.def("__copy__", [](const DockingScenario& s) { return DockingScenario(s); });
  c.def("__deepcopy__", [](const DockingScenario& s, py::handle) { return DockingScenario(s); });
  c.def("__eq__", [](const DockingScenario& a, const DockingScenario& b) {
    return DockingScenarioToYaml(a) == DockingScenarioToYaml(b);
  });
  c.def("__repr__", [](const DockingScenario& s) {
    return "<safedock.DockingScenario filter=" + s.safety_filter.kind + " horizon=" + std::to_string(s.horizon) + ">";
  });
}

// Every key of the training config's YAML is a property of its name, but for three:
// `scenario` is the DockingScenario object (its file is `scenario_file`), `lambda` is a
// Python keyword, and `exit_test` is the name the environments' arguments use.
const std::map<std::string, std::string>& TrainingConfigRenames() {
  static const std::map<std::string, std::string> renames = {
      {"scenario", "scenario_file"}, {"lambda", "gae_lambda"}, {"violation_test", "exit_test"}};
  return renames;
}

void BindTrainingConfigFields(py::class_<DockingTrainingConfig>& c) {
  c.def_readwrite("scenario", &DockingTrainingConfig::scenario, "The task's scenario (a copy: assign to change it).");
  DefFieldProperties(c, rl::DockingTrainingConfigFields(), TrainingConfigRenames(), "TrainingConfig");
}

void BindTrainingConfig(py::module_& m) {
  py::class_<DockingTrainingConfig> c(m, "TrainingConfig",
                                      "A PPO training run on the docking task (learning/docking/docking_training_config.h): "
                                      "the scenario, the observation, the exit test, PPO's settings. Every key of the "
                                      "YAML format is a property (fields() lists them; a value set is range-checked at "
                                      "once, validate() checks across fields).");
  c.def(py::init<>(), "The paper's configuration (the defaults of the training config file).");
  BindTrainingConfigFields(c);
  c.def("to_yaml", &rl::DockingTrainingConfigToYaml, "The config as YAML that from_yaml reads back identically.");
  c.def_static("from_yaml", &rl::ParseDockingTrainingConfig, py::arg("text"), py::arg("source") = "<config>",
               py::arg("base_dir") = ".",
               "Reads a config from YAML text (a relative scenario path is taken relative to base_dir). Raises "
               "ValueError '<source>:<line>: ...'.");
  c.def_static("load", &rl::LoadDockingTrainingConfig, py::arg("path"), "Reads a config file (as from_yaml).");
  c.def(
      "save",
      [](const DockingTrainingConfig& t, const std::string& path) { WriteFileAtomically(path, rl::DockingTrainingConfigToYaml(t)); },
      py::arg("path"), "Writes the config's YAML to `path` (atomically).");
  c.def("validate", &rl::ValidateDockingTrainingConfig, "Raises ValueError naming the key for an out-of-range value.");
  c.def("copy", [](const DockingTrainingConfig& t) { return DockingTrainingConfig(t); }, "An independent copy.");
}

}  // namespace

void BindScenario(py::module_& m) {
  BindDockingScenario(m);
  BindTrainingConfig(m);
}

}  // namespace safedock::python
