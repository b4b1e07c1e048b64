#pragma once
/// @file
/// RunDockingEpisode: one episode of the docking loop, with what the seed reports.

#include <cstdint>
#include <string>
#include <vector>

#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/systems/primitives/vector_log_sink.h"

namespace safedock {

/// What one episode did.
struct DockingEpisodeResult {
  std::uint64_t seed = 0;
  double end_time = 0.0;           ///< the horizon, or the violation time [s]
  bool violated = false;           ///< the error left the funnel (|e1| or |e2| >= 1)
  double violation_time = 0.0;     ///< [s], if violated
  std::string violation_which;     ///< "e1" or "e2", if violated
  double violation_value = 0.0;    ///< |e1| or |e2| there, if violated
  std::string violation_message;   ///< the termination (FormatSimulatorStatus) or FunnelViolation text, if violated
  double max_e1_norm = 0.0;        ///< over every accepted step (and the exit point)
  double max_e2_norm = 0.0;        ///< over every accepted step (and the exit point)
  std::vector<double> onsets;      ///< intervention onsets (alpha leaves 0) [s]
  std::vector<double> releases;    ///< times alpha returned to 0 [s]
  double active_time_fraction = 0.0;  ///< time with alpha > 0 / end_time
  long steps = 0;                  ///< integrator steps
  long derivative_evaluations = 0;
  double wall_time_s = 0.0;
  VectorLog log;                   ///< DockingDiagram::LogColumns() every log_period (empty if 0)
};

/// Runs one episode of `docking` (built from `scenario`) with the policy's random
/// generator seeded with `seed`, from scenario.initial_state at t = 0 to the
/// horizon, stopping early where the error leaves the funnel.
DockingEpisodeResult RunDockingEpisode(const DockingDiagram& docking, const DockingScenario& scenario,
                                       std::uint64_t seed);

/// The episode's log as CSV: t, DockingDiagram::LogColumns(), funnel_radius.
std::string DockingEpisodeCsv(const DockingEpisodeResult& result, const DockingScenario& scenario);

}  // namespace safedock
