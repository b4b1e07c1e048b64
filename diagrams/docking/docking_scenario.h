#pragma once
/// @file
/// DockingScenario: everything one run of the guarded docking loop depends on.

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "safedock/common/config_schema.h"
#include "safedock/common/trajectories/trajectory.h"
#include "safedock/diagrams/docking/safety_filter_choice.h"
#include "safedock/diagrams/simulator_config.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/funnel_profile.h"
#include "safedock/systems/satellite/satellite_parameters.h"

namespace safedock {

/// The funnel's shape: 1/phi(t) is the funnel radius (the bound on |e(t)|).
struct FunnelSpec {
  /// kConstant (the paper's), kExponential, or kProfile (a C2 profile through knots,
  /// e.g. shaped by `safedock plan` from the clearance along a planned reference).
  enum class Kind { kConstant, kExponential, kProfile };
  Kind kind = Kind::kConstant;
  double phi = 8.0 / 3.14159265358979323846;  ///< kConstant: phi [1/rad] (the paper: 8/pi)
  double r0 = 0.5;                            ///< kExponential: radius at t = 0
  double r_inf = 0.1;                         ///< kExponential: radius as t -> inf (> 0)
  double c = 0.1;                             ///< kExponential: decay rate [1/s]
  /// kProfile: the knots (times [s], phi [1/(m, rad)]); shared, immutable.
  std::shared_ptr<const FunnelProfile> profile;
};

/// The funnel function `spec` describes (throws std::invalid_argument for bad
/// parameters, or a kProfile spec without a profile).
FunnelFunction FunnelFromSpec(const FunnelSpec& spec);

/// Noise on the measurements the safety filter and the policy read (the plant's y and
/// y_dot; the funnel is judged on the true error): independent Gaussian noise on each
/// component, drawn every `period` seconds and held in between (a sampled sensor).
/// Zero standard deviations: exact measurements (the paper's).
struct MeasurementNoise {
  double y_sigma = 0.0;      ///< standard deviation on y [m, rad], >= 0
  double y_dot_sigma = 0.0;  ///< standard deviation on y_dot [m/s, rad/s], >= 0
  double period = 0.05;      ///< sensor period [s], > 0
  /// Whether any noise is applied (a standard deviation > 0).
  bool enabled() const { return y_sigma > 0.0 || y_dot_sigma > 0.0; }
};

/// One run of the docking loop: plant, reference, funnel controller, dwell-time
/// activation, safety filter and sampled policy. The defaults are the paper's.
struct DockingScenario {
  /// The filter that guards u_RL, by its registered name (SafetyLayerRegistry), and
  /// its settings: the paper's dwell-time funnel by default; "none" is the paper's
  /// pure RL, u = u_RL. In YAML: `safety_filter: {kind: NAME, KEY: VALUE, ...}`.
  SafetyFilterChoice safety_filter;
  FunnelSpec funnel;               ///< funnel function phi
  double lambda = 0.8;             ///< activation threshold on |e2|, in (0, 1)
  double dwell_time = 1.0;         ///< t_d [s], > 0
  double policy_period = 1.0;      ///< Delta h [s], > 0
  double horizon = 60.0;           ///< episode length T [s], > 0
  Eigen::Matrix<double, 9, 1> action_lower;  ///< per-input lower bound of u_RL
  Eigen::Matrix<double, 9, 1> action_upper;  ///< per-input upper bound of u_RL
  /// "paper" (the paper's), or a planned reference file (relative to the working
  /// directory; in a scenario file, relative to that file's folder).
  std::string reference = "paper";
  Eigen::Matrix<double, 18, 1> initial_state = Eigen::Matrix<double, 18, 1>::Zero();  ///< (q, qdot)
  SimulatorConfig integrator;      ///< method and tolerances
  /// The simulated plant's parameters (the paper's Table 1 by default). Everything
  /// model-based in the loop (the CBF filter's model, a greedy adversary) keeps the
  /// paper's nominal values, so a change here is a model mismatch.
  SatelliteParameters plant;
  /// Actuator saturation: 0, the paper's, leaves the plant input unclipped; k > 0 clips
  /// each element of the combined input u to [-k b_i, k b_i], b_i = max(|action_lower_i|,
  /// |action_upper_i|) (k times the RL bound).
  double input_limit = 0.0;
  MeasurementNoise measurement_noise;  ///< on what the filter and the policy measure
  double log_period = 0.1;         ///< trajectory CSV sample period [s]; 0: no log (training)

    /// The paper's scenario (the default-constructed one).
  DockingScenario();
};

/// The scenario's schema: every key of its YAML file but the `safety_filter` map (its
/// kind and settings come from SafetyLayerRegistry), `funnel.enabled` (the old switch,
/// still read) and a profile funnel's knots (`funnel.phi.times`, `funnel.phi.values`),
/// in file order. It drives ParseDockingScenario, DockingScenarioToYaml, the per-field
/// checks of ValidateDockingScenario (before the checks across fields), the Python
/// properties of safedock.DockingScenario and the settings table of docs/control.md.
const config::FieldTable<DockingScenario>& DockingScenarioFields();
/// The Markdown settings table of docs/control.md ("The scenario"): key, default, range,
/// units and meaning of every field of DockingScenarioFields().
std::string DockingScenarioSettingsTable();

/// Reads a scenario from YAML text; keys left out keep their defaults. Throws
/// std::invalid_argument naming the key and line for unknown keys, keys given twice
/// (in any map), wrong types and out-of-range values, and for an initial state that breaks the funnel theorem's
/// precondition (|e1(0)| < 1, |e2(0)| < 1) with that reason. `source` names the
/// text in messages (a file name).
DockingScenario ParseDockingScenario(const std::string& yaml, const std::string& source = "<scenario>");
/// Reads a scenario file (as ParseDockingScenario). A relative `reference` path is
/// taken relative to the file's folder and returned absolute.
DockingScenario LoadDockingScenario(const std::string& path);
/// The scenario as commented YAML that ParseDockingScenario reads back identically.
std::string DockingScenarioToYaml(const DockingScenario& scenario);
/// The most policy periods an episode may last (horizon / policy.period): an episode
/// ends, and its per-step records fit in memory (the paper's: 600).
inline constexpr double kMaxPolicyStepsPerEpisode = 1e7;
/// Throws std::invalid_argument if any value is out of range (as the parser does).
void ValidateDockingScenario(const DockingScenario& scenario);
/// Throws std::invalid_argument if the (valid) scenario's initial state breaks the
/// funnel precondition (|e1(0)| < 1, |e2(0)| < 1) against `reference`, the one the
/// scenario names; the message names the reference (file), |e1(0)| or |e2(0)| and
/// the bound. The parser checks the paper reference; MakeScenarioReference checks a
/// planned reference file when it loads it.
void CheckFunnelPrecondition(const DockingScenario& scenario, const Trajectory& reference);

}  // namespace safedock
