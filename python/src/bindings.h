#pragma once
/// @file
/// The topics of the `safedock._safedock` extension, one translation unit each
/// (python/src/bind_*.cc); module.cc calls them in this order.

#include <pybind11/pybind11.h>

namespace safedock::python {

/// DockingScenario and DockingTrainingConfig: YAML load/parse/save, editable fields.
void BindScenario(pybind11::module_& m);
/// Policies: the Policy base, ZeroPolicy, UniformRandomPolicy, a Python callable as a
/// Policy, and trained checkpoints (TrainedPolicy.act).
void BindPolicies(pybind11::module_& m);
/// The environment cores behind safedock.DockingEnv and safedock.DockingVectorEnv.
void BindEnvironments(pybind11::module_& m);
/// run_episode: one episode of the docking loop, its trajectory and summary.
void BindEpisodes(pybind11::module_& m);
/// The framework: System, ports, Context, Diagram, DiagramBuilder, Simulator.
void BindDiagrams(pybind11::module_& m);
/// The library's blocks, each added through DiagramBuilder.AddSystem(cls, ...).
void BindBlocks(pybind11::module_& m);
/// plan(): a planned, certified docking reference (planning/reference_planner.h).
void BindPlanning(pybind11::module_& m);

}  // namespace safedock::python
