#pragma once
/// @file
/// `safedock simulate open-loop`: the satellite plant under a piecewise-constant input
/// (the simulation itself: diagrams/open_loop.h).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/diagrams/open_loop.h"

namespace safedock::apps {

/// Reads INPUT.csv (header t,u1,...,u9); throws "path:line: ..." on any defect.
InputSchedule ReadSatelliteInputSchedule(const std::string& path);
/// Parses --initial-state: a CSV file with the 18 state names as header and one row,
/// or a comma-separated list of 18 numbers. Throws saying what was wrong.
Eigen::VectorXd ParseInitialState(const std::string& spec);
/// The satellite's trajectory as CSV: the header t, the 18 state names, u1..u9.
std::string SatelliteTrajectoryCsv(const std::vector<OpenLoopRow>& rows);
/// The largest --t-final [s].
inline constexpr double kMaxOpenLoopTFinal = 1e6;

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
/// Runs `safedock simulate open-loop`; returns the exit code, throws on errors
/// (UsageError for a --t-final out of range or not after the last input time).
int RunOpenLoop(const OpenLoopOptions& options);

}  // namespace safedock::apps
