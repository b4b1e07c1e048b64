// The C++ cores of safedock.DockingEnv and safedock.DockingVectorEnv (the Gymnasium
// shape is added in python/safedock/environments.py). Every step and reset runs with
// the GIL released; arrays are checked (shape, finite) before it is.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.h"
#include "numpy_conversions.h"
#include "scenario_clearance.h"
#include "safedock/learning/docking/docking_environment.h"
#include "safedock/learning/docking/docking_training_config.h"
#include "safedock/learning/environments/vector_environment.h"

namespace py = pybind11;

namespace safedock::python {
namespace {

using rl::DockingTrainingConfig;

// The task of `config` with the funnel switched as `funnel` says (unset: the scenario's).
std::shared_ptr<const rl::DockingTask> MakeTask(DockingTrainingConfig config, std::optional<bool> funnel) {
  if (funnel) config.scenario.safety_filter = FunnelSwitched(config.scenario.safety_filter, *funnel);
  rl::ValidateDockingTrainingConfig(config);
  return rl::DockingTask::Make(config.scenario, config.observation, config.exit_test,
                               ClearanceOf(config.scenario));
}

// Holds `busy` for one reset or step: the GIL is released inside, so two Python threads
// could otherwise step one environment at once. A second caller is refused, not queued.
std::unique_lock<std::mutex> ClaimForOneCall(std::mutex& busy, const char* who) {
  std::unique_lock<std::mutex> lock(busy, std::try_to_lock);
  if (!lock) {
    throw std::runtime_error(std::string(who) + " is being reset or stepped by another thread; use one environment per thread");
  }
  return lock;
}

py::dict MetricsDict(const rl::EpisodeMetrics& metrics) {
  py::dict d;
  for (const auto& [name, value] : metrics) d[py::str(name)] = value;
  return d;
}

/// One docking environment (DockingEnvironment) for Python.
class DockingEnvCore {
 public:
  DockingEnvCore(const DockingTrainingConfig& config, std::optional<bool> funnel)
      : task_(MakeTask(config, funnel)), env_(task_), observation_(env_.observation_size()) {}

  int observation_size() const { return env_.observation_size(); }
  int action_size() const { return env_.action_size(); }
  const rl::DockingEnvironment& env() const { return env_; }

  py::array_t<double> Reset(std::uint64_t seed) {
    const auto claim = ClaimForOneCall(busy_, "this DockingEnv");
    {
      py::gil_scoped_release release;
      env_.Reset(seed, observation_);
    }
    return ToArray(observation_);
  }

  py::tuple Step(py::handle action) {
    const Eigen::VectorXd a = ToFiniteVector(action, env_.action_size(), "action");
    const auto claim = ClaimForOneCall(busy_, "this DockingEnv");
    rl::StepResult result;
    {
      py::gil_scoped_release release;
      result = env_.Step(a, observation_);
    }
    return py::make_tuple(ToArray(observation_), result.reward, result.terminated, result.truncated);
  }

 private:
  std::shared_ptr<const rl::DockingTask> task_;
  rl::DockingEnvironment env_;
  Eigen::VectorXd observation_;
  std::mutex busy_;
};

/// N docking environments on the C++ thread pool (VectorEnvironment) for Python, with
/// Gymnasium's same-step autoreset: an environment whose episode ended in a step is
/// reset in that step with the seed the caller gave for it.
class DockingVectorEnvCore {
 public:
  DockingVectorEnvCore(const DockingTrainingConfig& config, std::optional<bool> funnel, int num_environments,
                       int num_threads)
      : task_(MakeTask(config, funnel)),
        envs_([this](int) { return std::make_unique<rl::DockingEnvironment>(task_); }, num_environments, num_threads),
        active_(static_cast<std::size_t>(num_environments), 1) {}

  int num_environments() const { return envs_.num_environments(); }
  int num_threads() const { return envs_.num_threads(); }
  int observation_size() const { return envs_.observation_size(); }
  int action_size() const { return envs_.action_size(); }

  py::array_t<double> Reset(const std::vector<std::uint64_t>& seeds) {
    CheckSeeds(seeds);
    const auto claim = ClaimForOneCall(busy_, "this DockingVectorEnv");
    {
      py::gil_scoped_release release;
      envs_.ResetAll(seeds, &observations_);
    }
    return ColumnsToRows(observations_);
  }

  // (observations, rewards, terminated, truncated, final observations, metrics of the
  // finished episodes by index); `next_seeds[i]` resets environment i if it finished.
  py::tuple Step(py::handle actions, const std::vector<std::uint64_t>& next_seeds) {
    CheckSeeds(next_seeds);
    const auto claim = ClaimForOneCall(busy_, "this DockingVectorEnv");
    if (observations_.cols() != num_environments()) throw std::logic_error("DockingVectorEnv.step called before reset()");
    ToFiniteColumns(actions, num_environments(), action_size(), "actions", &actions_);
    std::vector<char> done(active_.size(), 0);
    {
      py::gil_scoped_release release;
      envs_.Step(actions_, active_, &observations_, &results_);
      for (std::size_t i = 0; i < done.size(); ++i) done[i] = results_[i].done() ? 1 : 0;
      final_observations_ = observations_;
    }
    py::dict metrics;
    for (std::size_t i = 0; i < done.size(); ++i) {
      if (done[i]) metrics[py::int_(i)] = MetricsDict(envs_.environment(static_cast<int>(i)).GetEpisodeMetrics());
    }
    {
      py::gil_scoped_release release;
      envs_.ResetSome(done, next_seeds, &observations_);
    }
    return py::make_tuple(ColumnsToRows(observations_), Rewards(), Flags(true), Flags(false),
                          ColumnsToRows(final_observations_), metrics);
  }

 private:
  void CheckSeeds(const std::vector<std::uint64_t>& seeds) const {
    if (seeds.size() != static_cast<std::size_t>(num_environments())) {
      throw std::invalid_argument("seeds has " + std::to_string(seeds.size()) + " entries; expected one per environment (" +
                                  std::to_string(num_environments()) + ")");
    }
  }
  py::array_t<double> Rewards() const {
    py::array_t<double> r(static_cast<py::ssize_t>(results_.size()));
    for (std::size_t i = 0; i < results_.size(); ++i) r.mutable_at(i) = results_[i].reward;
    return r;
  }
  py::array_t<bool> Flags(bool terminated) const {
    py::array_t<bool> f(static_cast<py::ssize_t>(results_.size()));
    for (std::size_t i = 0; i < results_.size(); ++i) f.mutable_at(i) = terminated ? results_[i].terminated : results_[i].truncated;
    return f;
  }

  std::shared_ptr<const rl::DockingTask> task_;
  rl::VectorEnvironment envs_;
  std::vector<char> active_;
  Eigen::MatrixXd actions_, observations_, final_observations_;
  std::vector<rl::StepResult> results_;
  std::mutex busy_;
};

void BindEnvCore(py::module_& m) {
  py::class_<DockingEnvCore>(m, "_DockingEnvCore", "The C++ core of safedock.DockingEnv (use that).")
      .def(py::init<const DockingTrainingConfig&, std::optional<bool>>(), py::arg("config"), py::arg("funnel") = py::none())
      .def_property_readonly("observation_size", &DockingEnvCore::observation_size)
      .def_property_readonly("action_size", &DockingEnvCore::action_size)
      .def("reset", &DockingEnvCore::Reset, py::arg("seed"))
      .def("step", &DockingEnvCore::Step, py::arg("action"))
      .def("metrics", [](const DockingEnvCore& e) { return MetricsDict(e.env().GetEpisodeMetrics()); })
      .def_property_readonly("time", [](const DockingEnvCore& e) { return e.env().time(); })
      .def_property_readonly("steps", [](const DockingEnvCore& e) { return e.env().steps(); })
      .def_property_readonly("episode_return", [](const DockingEnvCore& e) { return e.env().episode_return(); })
      .def_property_readonly("done", [](const DockingEnvCore& e) { return e.env().done(); })
      .def_property_readonly("scenario", [](const DockingEnvCore& e) { return e.env().task().scenario; })
      .def_property_readonly("observation_names", [](const DockingEnvCore& e) {
        return DockingDiagram::ObservationNames(e.env().task().observation);
      });
}

void BindVectorEnvCore(py::module_& m) {
  py::class_<DockingVectorEnvCore>(m, "_DockingVectorEnvCore", "The C++ core of safedock.DockingVectorEnv (use that).")
      .def(py::init<const DockingTrainingConfig&, std::optional<bool>, int, int>(), py::arg("config"), py::arg("funnel"),
           py::arg("num_envs"), py::arg("num_threads"))
      .def_property_readonly("num_envs", &DockingVectorEnvCore::num_environments)
      .def_property_readonly("num_threads", &DockingVectorEnvCore::num_threads)
      .def_property_readonly("observation_size", &DockingVectorEnvCore::observation_size)
      .def_property_readonly("action_size", &DockingVectorEnvCore::action_size)
      .def("reset", &DockingVectorEnvCore::Reset, py::arg("seeds"))
      .def("step", &DockingVectorEnvCore::Step, py::arg("actions"), py::arg("next_seeds"));
}

}  // namespace

void BindEnvironments(py::module_& m) {
  BindEnvCore(m);
  BindVectorEnvCore(m);
}

}  // namespace safedock::python
