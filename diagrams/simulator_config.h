#pragma once
/// @file
/// SimulatorConfig: the integration method and its tolerances.

#include <string>
#include <string_view>

namespace safedock {

/// The integration methods the Simulator offers.
enum class IntegratorScheme {
  kCvodeBdf,    ///< SUNDIALS CVODE, BDF with a dense direct linear solver (stiff loops)
  kCvodeAdams,  ///< SUNDIALS CVODE, Adams-Moulton with fixed-point iteration (smooth, non-stiff)
  kArkodeErk,   ///< SUNDIALS ARKODE, explicit adaptive Runge-Kutta (Dormand-Prince 5(4))
  kRk4,         ///< classical Runge-Kutta 4 with a fixed step
  /// Dormand-Prince 5(4) in safedock itself (no SUNDIALS): dense output, cheap restarts
  /// at events that leave the continuous state alone, one evaluation per step shared
  /// with the witnesses and per-step publishes.
  kDopri5,
};

/// The scheme's command-line name: cvode-bdf, cvode-adams, arkode-erk, rk4 or dopri5.
std::string to_string(IntegratorScheme scheme);
/// Parses a command-line name; throws std::invalid_argument listing the valid names.
IntegratorScheme ParseIntegratorScheme(std::string_view name);

/// How the Simulator integrates.
struct SimulatorConfig {
  IntegratorScheme integrator = IntegratorScheme::kCvodeBdf;
  double rtol = 1e-6;                ///< relative tolerance (adaptive methods)
  double atol = 1e-8;                ///< absolute tolerance (adaptive methods)
  double max_step = 0.0;             ///< largest step, seconds; 0 = no limit (adaptive methods)
  /// Smallest step of the adaptive methods, seconds. A method that would need a
  /// smaller one fails instead (e.g. creeping up to where a block cannot be evaluated).
  double min_step = 1e-12;
  double fixed_step = 1e-3;          ///< step of RK4, seconds
  double witness_tolerance = 1e-10;  ///< width of RK4's bracket of a witness crossing, seconds
};

}  // namespace safedock
