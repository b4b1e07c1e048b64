#pragma once
/// @file
/// Open-loop simulation of the satellite plant under a piecewise-constant input.

#include <string>
#include <vector>

#include "safedock/diagrams/simulator_config.h"
#include "safedock/systems/satellite/satellite_dynamics.h"

namespace safedock::apps {

/// Inputs u(t) = u[k] for t in [t[k], t[k+1]) (zero-order hold), times increasing.
struct InputSchedule {
  std::vector<double> t;
  std::vector<Vector9d> u;
};

/// One row of an open-loop trajectory: the state at `t` and the input applied from `t` on.
struct TrajectoryRow {
  double t;
  Eigen::Matrix<double, 18, 1> state;
  Vector9d u;
};

/// Reads INPUT.csv (header t,u1,...,u9); throws "path:line: ..." on any defect.
InputSchedule ReadInputSchedule(const std::string& path);
/// Parses --initial-state: a CSV file with the 18 state names as header and one row,
/// or a comma-separated list of 18 numbers. Throws saying what was wrong.
Eigen::Matrix<double, 18, 1> ParseInitialState(const std::string& spec);
/// The largest final time SimulateOpenLoop takes [s].
inline constexpr double kMaxOpenLoopTFinal = 1e6;

/// Simulates from schedule.t[0] to t_final (> every schedule time) from x0. Returns
/// one row per schedule time plus one at t_final (holding the last input).
std::vector<TrajectoryRow> SimulateOpenLoop(const SatelliteParameters& parameters, const InputSchedule& schedule,
                                            const Eigen::Matrix<double, 18, 1>& x0, double t_final,
                                            const SimulatorConfig& config);
/// The trajectory as CSV with the header t, the 18 state names, u1..u9.
std::string TrajectoryCsv(const std::vector<TrajectoryRow>& rows);

/// Options of `safedock simulate open-loop`.
struct OpenLoopOptions {
  std::string input_csv;
  double t_final = 0.0;
  std::string out_csv;
  std::string initial_state;
  std::string integrator = "cvode-bdf";
  double rtol = 1e-8;
  double atol = 1e-10;
};
/// Runs `safedock simulate open-loop`; returns the exit code, throws on errors.
int RunOpenLoop(const OpenLoopOptions& options);

}  // namespace safedock::apps
