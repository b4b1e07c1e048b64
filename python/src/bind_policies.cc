// Policies in Python: the library's (zero, uniform random, trained checkpoints) and
// Python callables, usable in run_episode and in a SampledPolicy block.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <random>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "numpy_conversions.h"
#include "policies.h"
#include "safedock/learning/docking/learned_policy.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/control/zero_policy.h"

namespace py = pybind11;

namespace safedock::python {

PythonCallablePolicy::PythonCallablePolicy(py::object function, int observation_size, int action_size)
    : function_(std::move(function)), observation_size_(observation_size), action_size_(action_size) {
  if (!PyCallable_Check(function_.ptr())) {
    throw std::invalid_argument("policy is a " + std::string(py::str(py::type::of(function_).attr("__name__"))) +
                                "; expected None, a safedock.Policy, a checkpoint path or a callable obs -> action");
  }
}

PythonCallablePolicy::~PythonCallablePolicy() {
  if (!Py_IsInitialized()) {
    function_.release();  // the interpreter is gone: nothing to decrement
    return;
  }
  py::gil_scoped_acquire gil;
  function_ = py::object();
}

void PythonCallablePolicy::Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64&,
                               Eigen::Ref<Eigen::VectorXd> action) const {
  CheckSizes("PythonCallablePolicy", observation.size(), action.size());
  py::gil_scoped_acquire gil;
  py::object result = function_(ToArray(observation));
  action = ToFiniteVector(result, action_size_, "the policy's action");
}

std::shared_ptr<const Policy> PolicyFromPython(py::handle policy, int observation_size, int action_size) {
  if (policy.is_none()) return std::make_shared<ZeroPolicy>(observation_size, action_size);
  if (py::isinstance<Policy>(policy)) {
    std::shared_ptr<const Policy> cpp = policy.cast<std::shared_ptr<Policy>>();
    if (cpp->observation_size() != observation_size || cpp->action_size() != action_size) {
      throw std::invalid_argument("the policy maps " + std::to_string(cpp->observation_size()) + " -> " +
                                  std::to_string(cpp->action_size()) + "; expected " + std::to_string(observation_size) +
                                  " -> " + std::to_string(action_size));
    }
    return cpp;
  }
  return std::make_shared<PythonCallablePolicy>(py::reinterpret_borrow<py::object>(policy), observation_size, action_size);
}

namespace {

// The normalised action in [-1, 1] that DiagramEnvironment scales to `scaled` (the inverse of its map).
Eigen::VectorXd Normalize(const Eigen::VectorXd& scaled, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  return (2.0 * (scaled - lower).array() / (upper - lower).array() - 1.0).matrix();
}

void BindTrainedPolicy(py::module_& m) {
  py::class_<rl::TrainedDockingPolicy>(m, "TrainedPolicy",
                                       "A trained docking policy read from a `safedock train` checkpoint "
                                       "(learning/docking/learned_policy.h).")
      .def_static(
          "load",
          [](const std::string& path, bool deterministic) { return rl::LoadTrainedDockingPolicy(path, deterministic); },
          py::arg("path"), py::arg("deterministic") = true,
          "Reads a checkpoint. Raises RuntimeError or ValueError naming the file for a bad one.")
      .def_property_readonly(
          "policy", [](const rl::TrainedDockingPolicy& t) { return std::const_pointer_cast<Policy>(std::shared_ptr<const Policy>(t.policy)); },
          "The policy as a safedock.Policy (actions in plant-input units), for run_episode or SampledPolicy.")
      .def_readonly("scenario", &rl::TrainedDockingPolicy::scenario, "The training scenario.")
      .def_property_readonly(
          "observation",
          [](const rl::TrainedDockingPolicy& t) { return t.observation == DockingObservation::kFull ? "full" : "seed"; },
          "What it observes: 'full' (37) or 'seed' (18).")
      .def_property_readonly(
          "exit_test", [](const rl::TrainedDockingPolicy& t) { return std::string(FunnelExitTestName(t.exit_test)); },
          "The training's funnel exit test.")
      .def_readonly("iteration", &rl::TrainedDockingPolicy::iteration, "Training iterations done.")
      .def_property_readonly(
          "observation_size", [](const rl::TrainedDockingPolicy& t) { return t.policy->observation_size(); },
          "Number of observation elements.")
      .def_property_readonly(
          "action_size", [](const rl::TrainedDockingPolicy& t) { return t.policy->action_size(); }, "Number of actions.")
      .def(
          "act",
          [](const rl::TrainedDockingPolicy& t, py::handle observation, bool normalized, std::uint64_t seed) {
            const Eigen::VectorXd obs = ToFiniteVector(observation, t.policy->observation_size(), "observation");
            Eigen::VectorXd action(t.policy->action_size());
            std::mt19937_64 rng(seed);
            t.policy->Act(obs, rng, action);
            if (normalized) return ToArray(Normalize(action, t.scenario.action_lower, t.scenario.action_upper));
            return ToArray(action);
          },
          py::arg("observation"), py::arg("normalized") = true, py::arg("seed") = 0,
          "The action for one observation: normalised to [-1, 1] (what DockingEnv.step takes) by default, "
          "else in plant-input units. A stochastic policy draws from a generator seeded with `seed`.");
}

}  // namespace

void BindPolicies(py::module_& m) {
  py::class_<Policy, std::shared_ptr<Policy>>(m, "Policy", "An observation -> action map (systems/control/policy.h).")
      .def_property_readonly("observation_size", &Policy::observation_size, "Number of observation elements.")
      .def_property_readonly("action_size", &Policy::action_size, "Number of action elements.")
      .def(
          "act",
          [](const Policy& p, py::handle observation, std::uint64_t seed) {
            const Eigen::VectorXd obs = ToFiniteVector(observation, p.observation_size(), "observation");
            Eigen::VectorXd action(p.action_size());
            std::mt19937_64 rng(seed);
            p.Act(obs, rng, action);
            return ToArray(action);
          },
          py::arg("observation"), py::arg("seed") = 0,
          "The action for `observation` (units of the loop's action bounds), randomness from a generator seeded with `seed`.");
  py::class_<ZeroPolicy, Policy, std::shared_ptr<ZeroPolicy>>(m, "ZeroPolicy", "Always the zero action.")
      .def(py::init<int, int>(), py::arg("observation_size"), py::arg("action_size"), "A zero policy of these sizes.");
  py::class_<UniformRandomPolicy, Policy, std::shared_ptr<UniformRandomPolicy>>(
      m, "UniformRandomPolicy", "Actions drawn uniformly from the box [lower, upper].")
      .def(py::init([](int observation_size, py::handle lower, py::handle upper) {
             const Eigen::VectorXd lo = ToFiniteVector(lower, "lower");
             return std::make_shared<UniformRandomPolicy>(observation_size, lo, ToFiniteVector(upper, lo.size(), "upper"));
           }),
           py::arg("observation_size"), py::arg("lower"), py::arg("upper"),
           "Ignores observations of `observation_size`; draws each element uniformly from [lower_i, upper_i].");
  py::class_<PythonCallablePolicy, Policy, std::shared_ptr<PythonCallablePolicy>>(
      m, "CallablePolicy", "A Python callable obs -> action as a Policy (called with the GIL held).")
      .def(py::init<py::object, int, int>(), py::arg("function"), py::arg("observation_size"), py::arg("action_size"),
           "Calls `function(observation)` for each action.");
  BindTrainedPolicy(m);
}

}  // namespace safedock::python
