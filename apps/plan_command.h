#pragma once
/// @file
/// `safedock plan`: plan, smooth and certify a docking reference.

#include <cstdint>
#include <string>
#include <vector>

namespace safedock::apps {

class CommandRegistry;

/// The largest --duration [s] (the CSV and the certificate sample the whole reference).
inline constexpr double kMaxPlanDuration = 1e4;
/// The largest --time-limit [s] (one day).
inline constexpr double kMaxPlanTimeLimit = 86400.0;

/// Options of `safedock plan`.
struct PlanOptions {
  std::string scene;                 ///< scene YAML; empty: the built-in docking scene
  std::vector<double> goal;          ///< goal (theta1, psi1, theta2) [rad]; empty: IK of the grasp
  double duration = 30.0;            ///< reference duration [s]
  std::string planner = "rrtconnect";  ///< rrtconnect | rrtstar | bitstar | prmstar
  std::uint64_t seed = 1;            ///< OMPL seed
  double time_limit = 1.0;           ///< planning time limit [s]
  int iterations = 0;                ///< planner iteration budget (0: until the time limit)
  double phi = 30.0;                 ///< constant funnel phi [1/rad] (ignored with `scenario`)
  std::string scenario;              ///< docking scenario YAML: its funnel and horizon are used
  double max_velocity = 0.2;         ///< joint speed bound [rad/s]
  double max_acceleration = 0.05;    ///< joint acceleration bound [rad/s^2]
  double extra_margin = 0.02;        ///< clearance beyond the tube's margin [m]
  std::string out;                   ///< REF.yaml; REF.csv, REF_joints.png, REF_clearance.png beside it
  bool plots = true;                 ///< draw the PNG figures with gnuplot
  /// Shape a time-varying funnel from the clearance (ShapeFunnel): phi in [min_phi,
  /// the funnel's largest phi], |phi'|/phi <= max_log_rate, knots every knot_spacing.
  bool shape_funnel = false;
  double min_phi = 8.0 / 3.14159265358979323846;  ///< widest shaped funnel [1/(m, rad)] (the paper's 8/pi)
  double max_log_rate = 0.5;         ///< bound on |phi'|/phi of the shaped funnel [1/s]
  double knot_spacing = 1.0;         ///< knot spacing of the shaped funnel [s]
  std::string bound = "local";       ///< the certificate's displacement bound: local | global
};

/// Plans and writes the files (atomically). Returns 0 if the certificate holds, 3 (a
/// negative result, said on stderr) if the reference was written but is not certified;
/// throws on failure (nothing is written), UsageError for a bad option.
int RunPlan(const PlanOptions& options);

/// Adds `safedock plan` to `registry`.
void AddPlanCommand(CommandRegistry& registry);

}  // namespace safedock::apps
