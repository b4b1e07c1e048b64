#pragma once
/// @file
/// OdeSolver: the small interface between the Simulator and an integration method
/// (SUNDIALS CVODE, SUNDIALS ARKODE, fixed-step RK4). No SUNDIALS type appears here.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace safedock::internal {

/// A failure of the integration method itself (a SUNDIALS flag, a bad setting). The
/// Simulator adds the simulated system's name.
class OdeSolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The ODE x' = f(t, x) with guard functions g(t, x) whose zero crossings stop the
/// integration. Implemented by the Simulator over a System and its Context.
class OdeProblem {
 public:
  virtual ~OdeProblem() = default;
  /// Dimension of x.
  virtual int size() const = 0;
  /// xdot = f(t, x). May throw; solvers carry the exception out of C code.
  virtual void Derivatives(double t, const double* x, double* xdot) = 0;
  /// Number of guard functions.
  virtual int num_guards() const = 0;
  /// Which crossings count, per guard: -1 falling, +1 rising, 0 either.
  virtual const std::vector<int>& guard_directions() const = 0;
  /// g = guards(t, x). May throw.
  virtual void Guards(double t, const double* x, double* g) = 0;
};

/// Counters accumulated over the solver's whole life (across restarts).
struct OdeSolverCounters {
  long steps = 0;            ///< accepted steps
  long rejected_steps = 0;   ///< error-test and convergence failures
  long rhs_evaluations = 0;  ///< as reported by the method (including Jacobian estimates)
  long jacobian_evaluations = 0;
  long restarts = 0;
};

/// What one Step() reached.
struct OdeStepResult {
  double t = 0.0;             ///< time reached (the stop time exactly if reached)
  bool reached_stop = false;  ///< t equals the requested stop time
  bool root_found = false;    ///< a guard crossed zero at t; see crossings
  /// Per guard: +1 rose through zero, -1 fell through zero, 0 no crossing at t.
  const std::vector<int>* crossings = nullptr;
};

/// One accepted step at a time toward a stop time that is never passed.
class OdeSolver {
 public:
  virtual ~OdeSolver() = default;
  /// (Re)starts at time t0 from state x0 (size problem.size()).
  virtual void Reset(double t0, const double* x0) = 0;
  /// Takes one accepted step toward t_stop (> current time) and writes the state
  /// reached into x. Stops early at the first guard crossing. Throws on failure with
  /// the method's flag and message.
  virtual OdeStepResult Step(double t_stop, double* x) = 0;
  /// Writes into x the method's dense-output solution at time t, which must lie in
  /// the last step taken (between the time before the last Step() and the time it
  /// reached). May evaluate the problem (RK4 does).
  virtual void Interpolate(double t, double* x) = 0;
  /// Counters since construction.
  virtual OdeSolverCounters counters() const = 0;
  /// The method's name, e.g. "CVODE BDF".
  virtual std::string name() const = 0;
};

/// Tolerances and limits shared by the methods.
struct OdeSolverSettings {
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;           ///< seconds; 0 means no limit
  double min_step = 1e-12;         ///< seconds; adaptive methods fail rather than go below
  double fixed_step = 1e-3;        ///< RK4 step, seconds
  double witness_tolerance = 1e-10;  ///< RK4 root bracket width, seconds
};

/// CVODE with BDF and a dense direct linear solver (`bdf` true) or Adams-Moulton
/// with fixed-point iteration.
std::unique_ptr<OdeSolver> MakeCvodeSolver(OdeProblem* problem, const OdeSolverSettings& settings, bool bdf);
/// ARKODE's explicit adaptive Runge-Kutta (Dormand-Prince 5(4)).
std::unique_ptr<OdeSolver> MakeArkodeErkSolver(OdeProblem* problem, const OdeSolverSettings& settings);
/// Dormand-Prince 5(4) written here, with Hairer's dense output of order 4, witness
/// location by the Illinois method on it, and restarts that keep the step size when
/// they resume where the method stopped.
std::unique_ptr<OdeSolver> MakeDopri5Solver(OdeProblem* problem, const OdeSolverSettings& settings);
/// Classical fixed-step RK4; guard crossings are bracketed by bisection on the RK4
/// step length to settings.witness_tolerance.
std::unique_ptr<OdeSolver> MakeRk4Solver(OdeProblem* problem, const OdeSolverSettings& settings);

}  // namespace safedock::internal
