// run_episode: one episode of the guarded docking loop (RunDockingEpisode) from Python,
// its trajectory as NumPy arrays and its summary as a dict.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.h"
#include "numpy_conversions.h"
#include "policies.h"
#include "scenario_clearance.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/learning/docking/learned_policy.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

DockingObservation ObservationNamed(const std::string& name) {
  if (name == "seed") return DockingObservation::kSeed;
  if (name == "full") return DockingObservation::kFull;
  throw std::invalid_argument("observation = '" + name + "'; expected seed (18: the plant state) or full (37)");
}

FunnelExitTest ExitTestNamed(const std::string& name) {
  if (name == "continuous") return FunnelExitTest::kContinuousNorm;
  if (name == "sampled") return FunnelExitTest::kSampledComponents;
  throw std::invalid_argument("exit_test = '" + name + "'; expected continuous or sampled");
}

// {"t": (n,), column: (n,) for each of DockingDiagram::LogColumns()}.
py::dict TrajectoryDict(const VectorLog& log) {
  py::dict trajectory;
  const auto& columns = DockingDiagram::LogColumns();
  const int n = log.num_samples();
  py::array_t<double> t(n);
  for (int i = 0; i < n; ++i) t.mutable_at(i) = log.time(i);
  trajectory["t"] = t;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    py::array_t<double> column(n);
    for (int i = 0; i < n; ++i) column.mutable_at(i) = log.value(i)[static_cast<Eigen::Index>(c)];
    trajectory[py::str(columns[c])] = column;
  }
  return trajectory;
}

py::dict SummaryDict(const DockingEpisodeResult& r) {
  py::dict s;
  s["seed"] = r.seed;
  s["end_time"] = r.end_time;
  s["violated"] = r.violated;
  s["violation_time"] = r.violation_time;
  s["violation_which"] = r.violation_which;
  s["violation_value"] = r.violation_value;
  s["violation_component"] = r.violation_component;
  s["violation_message"] = r.violation_message;
  s["max_e1_norm"] = r.max_e1_norm;
  s["max_e2_norm"] = r.max_e2_norm;
  s["filter"] = r.filter;
  s["intervention_cost"] = r.intervention_cost;
  s["peak_correction"] = r.peak_correction;
  s["onsets"] = r.onsets;
  s["releases"] = r.releases;
  s["active_time_fraction"] = r.active_time_fraction;
  s["episode_return"] = r.episode_return;
  s["policy_steps"] = r.policy_steps;
  s["integrator_steps"] = r.steps;
  s["derivative_evaluations"] = r.derivative_evaluations;
  s["wall_time_s"] = r.wall_time_s;
  if (r.has_clearance) {  // a planned scene (ScenarioClearance)
    s["min_target_distance"] = r.min_target_distance;
    s["min_clearance"] = r.min_clearance;
    s["min_clearance_time"] = r.min_clearance_time;
    s["collided"] = r.collided;
  }
  return s;
}

py::dict RunEpisode(std::optional<DockingScenario> scenario, py::handle policy, std::uint64_t seed,
                    const std::string& observation, const std::string& exit_test, bool deterministic) {
  DockingLoopOptions options{ObservationNamed(observation), ExitTestNamed(exit_test), nullptr, nullptr};
  std::shared_ptr<const Policy> cpp_policy;
  if (py::isinstance<py::str>(policy)) {  // a checkpoint: its scenario and options unless a scenario is given
    rl::TrainedDockingPolicy trained = rl::LoadTrainedDockingPolicy(policy.cast<std::string>(), deterministic);
    if (!scenario) scenario = trained.scenario;
    options = trained.LoopOptions();
    cpp_policy = trained.policy;
  } else {
    cpp_policy = PolicyFromPython(policy, DockingDiagram::ObservationSize(options.observation), 9);
  }
  if (!scenario) scenario = DockingScenario();
  options.clearance = ClearanceOf(*scenario);
  DockingEpisodeResult result;
  {
    py::gil_scoped_release release;  // a Python policy takes it back for each action
    const DockingDiagram docking = MakeDockingDiagram(*scenario, cpp_policy, options);
    result = RunDockingEpisode(docking, seed);
  }
  py::dict out;
  out["trajectory"] = TrajectoryDict(result.log);
  out["summary"] = SummaryDict(result);
  return out;
}

}  // namespace

void BindEpisodes(py::module_& m) {
  m.def("run_episode", &RunEpisode, py::arg("scenario") = py::none(), py::arg("policy") = py::none(),
        py::arg("seed") = 0, py::arg("observation") = "seed", py::arg("exit_test") = "continuous",
        py::arg("deterministic") = true,
        "Runs one episode of the guarded docking loop (diagrams/docking/docking_episode.h).\n\n"
        "scenario: a DockingScenario (default: the seed's; a checkpoint's own if policy is a path).\n"
        "policy: None (zero action), a safedock.Policy, a callable obs -> action (9, plant-input units, clipped to "
        "the scenario's bounds), or the path of a `safedock train` checkpoint.\n"
        "seed: the policy's (and measurement noise's) random generator.\n"
        "observation: what a policy observes, 'seed' (18) or 'full' (37); exit_test: 'continuous' or 'sampled'.\n"
        "Returns {'trajectory': {'t': (n,), <column>: (n,) ...} every scenario.log_period s, "
        "'summary': {...}} (DockingEpisodeResult's fields; on a planned scenario also min_target_distance, "
        "min_clearance [m], min_clearance_time [s] and collided, at every integrator step).");
  m.def("log_columns", &DockingDiagram::LogColumns, "The trajectory's column names after t.");
}

}  // namespace safedock::python
