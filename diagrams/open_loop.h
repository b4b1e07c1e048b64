#pragma once
/// @file
/// Open-loop simulation: any system under a piecewise-constant input.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/diagrams/simulator_config.h"
#include "safedock/systems/framework/system.h"

namespace safedock {

/// Inputs u(t) = u[k] for t in [t[k], t[k+1]) (zero-order hold), times increasing.
struct InputSchedule {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> u;
};

/// One row of an open-loop trajectory: the state at `t` and the input applied from `t` on.
struct OpenLoopRow {
  double t = 0.0;
  Eigen::VectorXd state;
  Eigen::VectorXd u;
};

/// Reads a schedule CSV with the header t, `input_names` (one row per switching time,
/// times increasing); throws "path:line: ..." on any defect.
InputSchedule ReadInputSchedule(const std::string& path, const std::vector<std::string>& input_names);

/// Simulates `system` (its input port 0 fixed to the schedule's inputs, its
/// continuous state from `x0`) from schedule.t[0] to t_final (> every schedule time).
/// Returns one row per schedule time plus one at t_final (holding the last input).
/// Throws std::invalid_argument for an empty schedule or a t_final not after its last time.
std::vector<OpenLoopRow> SimulateOpenLoop(const System& system, const InputSchedule& schedule,
                                          const Eigen::VectorXd& x0, double t_final, const SimulatorConfig& config);

/// The trajectory as CSV: the header t, `state_names`, `input_names`, a row per OpenLoopRow.
std::string OpenLoopCsv(const std::vector<OpenLoopRow>& rows, const std::vector<std::string>& state_names,
                        const std::vector<std::string>& input_names);

}  // namespace safedock
