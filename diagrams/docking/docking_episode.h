#pragma once
/// @file
/// RunDockingEpisode: one episode of the docking loop, with what the paper reports.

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
  int violation_component = -1;    ///< the sampled exit test: the first component outside (0-8), else -1
  std::string violation_message;   ///< DockingExit::message: the termination, the failure or the sampled test's text
  std::string violation_source;    ///< the pathname of the block that stopped the run (empty if none named)
  /// With measurement noise: the exit was the filter's measured error's (where its law
  /// is undefined), not the true error's (DockingDiagram::true_error_monitor).
  bool violation_measured = false;
  /// The run was driven to the funnel's boundary (max |e1| or |e2| >= 0.999) where the
  /// funnel law is singular, and the integrator could not go on (steps below
  /// min_step): counted as leaving the funnel at |e2| = that maximum.
  bool violation_singular = false;
  double max_e1_norm = 0.0;        ///< over every accepted step (and the exit point)
  double max_e2_norm = 0.0;        ///< over every accepted step (and the exit point)
  std::string filter;              ///< the safety filter's name (DockingDiagram::filter_name())
  double intervention_cost = 0.0;  ///< the integral of the filter's intervention rate [input units x s]
  double peak_correction = 0.0;    ///< max |u - u_rl| over accepted steps [input units]
  std::vector<double> onsets;      ///< intervention onsets (alpha leaves 0) [s]
  std::vector<double> releases;    ///< times alpha returned to 0 [s]
  double active_time_fraction = 0.0;  ///< time with alpha > 0 / end_time
  /// Whether the loop recorded its clearance to a scene (DockingLoopOptions::clearance);
  /// the next four fields are meaningful only then.
  bool has_clearance = false;
  double min_target_distance = 0.0;  ///< smallest Clearance::to_obstacles, start and accepted steps [m]
  double min_clearance = 0.0;        ///< smallest Clearance::smallest, ditto [m]
  double min_clearance_time = 0.0;   ///< when min_clearance was seen [s]
  bool collided = false;             ///< min_clearance <= 0
  double episode_return = 0.0;     ///< the paper's return, sum of the per-step rewards (DockingEnvironment's)
  int policy_steps = 0;            ///< policy periods run (the last one may end early at an exit)
  long steps = 0;                  ///< integrator steps
  long derivative_evaluations = 0;
  double wall_time_s = 0.0;
  VectorLog log;                   ///< DockingDiagram::LogColumns() every log_period (empty if 0)
};

/// Runs one episode of `docking` under the scenario it was built from, through its
/// DockingEpisodeDriver (the policy's generator seeded with `seed`, the measurement
/// noise's, if any, with DockingNoiseSeed(seed)), from scenario.initial_state at
/// t = 0 to the horizon or the first exit from the funnel (DockingExit: found by a
/// witness, at the funnel's singular boundary, or by the paper's sampled test, as
/// DockingEnvironment ends its episodes). Errors propagate. Throws
/// std::invalid_argument for a learning diagram (no policy block: drive it with
/// DockingEnvironment) or one without its diagram.
DockingEpisodeResult RunDockingEpisode(const DockingDiagram& docking, std::uint64_t seed);

/// The seed of the measurement noise's generator in the episode whose policy seed is
/// `seed` (a SplitMix64 mix of it, so the two streams differ).
std::uint64_t DockingNoiseSeed(std::uint64_t seed);

/// The paper's reward for the policy step in which the error leaves the funnel at
/// `time` with |e| = `e_norm` (the pure-RL penalty, docs/learning.md):
/// (1 - |e|)/10 - (T - t)/Delta h (1 + |e|/10), T and Delta h from `scenario`.
double DockingExitReward(const DockingScenario& scenario, double time, double e_norm);

/// The episode's log as CSV: t, DockingDiagram::LogColumns(), funnel_radius.
std::string DockingEpisodeCsv(const DockingEpisodeResult& result, const DockingScenario& scenario);

/// Reserves room in `docking`'s log (if it has one) for a whole episode of its
/// scenario, so that logging does not allocate while simulating.
void ReserveDockingLog(const DockingDiagram& docking, Context* context);

}  // namespace safedock
