#pragma once
/// @file
/// Policies from Python: a callable observation -> action as a safedock::Policy, and
/// the conversion of run_episode's `policy` argument.

#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "safedock/systems/control/policy.h"

namespace safedock::python {

/// A Python callable `f(observation) -> action` (observation a float64 array of
/// observation_size() entries, action an array-like of action_size() entries, in the
/// units of the loop's action bounds) as a Policy. Act() takes the GIL, so a diagram
/// running it may be simulated with the GIL released; a Python exception in `f`
/// propagates unchanged, and a wrong-sized or non-finite action raises ValueError.
class PythonCallablePolicy final : public Policy {
 public:
  /// Calls `function` (callable) for observations of `observation_size` and actions of `action_size`.
  PythonCallablePolicy(pybind11::object function, int observation_size, int action_size);
  ~PythonCallablePolicy() override;

  int observation_size() const override { return observation_size_; }
  int action_size() const override { return action_size_; }
  void Act(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
           Eigen::Ref<Eigen::VectorXd> action) const override;

 private:
  pybind11::object function_;
  int observation_size_;
  int action_size_;
};

/// run_episode's and SampledPolicy's `policy` argument as a Policy for observations of
/// `observation_size` and 9 actions: None -> ZeroPolicy, a safedock.Policy as is (its
/// sizes checked), a callable -> PythonCallablePolicy. Throws std::invalid_argument
/// (ValueError) naming what was given otherwise.
std::shared_ptr<const Policy> PolicyFromPython(pybind11::handle policy, int observation_size, int action_size);

}  // namespace safedock::python
