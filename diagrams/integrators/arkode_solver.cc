// ARKODE's explicit Runge-Kutta stepper (SUNDIALS 6.4.1, ARKODE 5.4.1) behind the
// OdeSolver interface: Dormand-Prince 5(4) with adaptive steps and ARKODE's own root
// finding. The same stop-time and statistics quirks as CVODE are handled as there.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <arkode/arkode_erkstep.h>

#include "safedock/diagrams/integrators/ode_solver.h"
#include "safedock/diagrams/integrators/sundials_support.h"

namespace safedock::internal {
namespace {

class ArkodeErkSolver final : public OdeSolver {
 public:
  ArkodeErkSolver(OdeProblem* problem, const OdeSolverSettings& settings)
      : problem_(problem), settings_(settings), n_(problem->size()), sun_(n_),
        crossings_(problem->num_guards(), 0) {
    dky_ = N_VNew_Serial(n_ > 0 ? n_ : 1, sun_.context());
    if (dky_ == nullptr) throw OdeSolverError("N_VNew_Serial failed");
  }

  ~ArkodeErkSolver() override {
    if (mem_ != nullptr) ERKStepFree(&mem_);
    N_VDestroy(dky_);
  }

  std::string name() const override { return name_; }

  void Reset(double t0, const double* x0) override {
    std::copy(x0, x0 + n_, sun_.y_data());
    t_ = t0;
    if (mem_ == nullptr) {
      mem_ = ERKStepCreate(&ArkodeErkSolver::Rhs, t0, sun_.y(), sun_.context());
      if (mem_ == nullptr) throw OdeSolverError("ERKStepCreate failed");
      CheckFlag(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
      CheckFlag(ERKStepSetErrHandlerFn(mem_, &SundialsResources::ErrorHandler, &sun_), "ERKStepSetErrHandlerFn");
      CheckFlag(ERKStepSStolerances(mem_, settings_.rtol, settings_.atol), "ERKStepSStolerances");
      CheckFlag(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
      CheckFlag(ERKStepSetMaxNumSteps(mem_, 100000), "ERKStepSetMaxNumSteps");
      if (settings_.max_step > 0) CheckFlag(ERKStepSetMaxStep(mem_, settings_.max_step), "ERKStepSetMaxStep");
      if (settings_.min_step > 0) CheckFlag(ERKStepSetMinStep(mem_, settings_.min_step), "ERKStepSetMinStep");
      const int ng = problem_->num_guards();
      if (ng > 0) {
        CheckFlag(ERKStepRootInit(mem_, ng, &ArkodeErkSolver::Roots), "ERKStepRootInit");
        std::vector<int> dirs = problem_->guard_directions();
        CheckFlag(ERKStepSetRootDirection(mem_, dirs.data()), "ERKStepSetRootDirection");
        CheckFlag(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
      }
    } else {
      accumulated_ = counters();  // ERKStepReInit zeroes ARKODE's own counters
      ++accumulated_.restarts;
      // The first step after a restart is estimated afresh. Reusing the last step
      // size saves the ramp-up but can step over a whole excursion of a witness
      // guard (a bouncing ball's next flight) without seeing its sign change.
      CheckFlag(ERKStepReInit(mem_, &ArkodeErkSolver::Rhs, t0, sun_.y()), "ERKStepReInit");
    }
  }

  OdeStepResult Step(double t_stop, double* x) override {
    CheckFlag(ERKStepSetStopTime(mem_, t_stop), "ERKStepSetStopTime");
    double t_reached = t_;
    const int flag = ERKStepEvolve(mem_, t_stop, sun_.y(), &t_reached, ARK_ONE_STEP);
    sun_.AfterCall(flag, &ERKStepGetReturnFlagName, name_, t_reached);
    const OdeStepResult result = ClassifyStep(
        flag == ARK_TSTOP_RETURN, flag == ARK_ROOT_RETURN, t_reached, t_stop, name_,
        [this](int* roots) { CheckFlag(ERKStepGetRootInfo(mem_, roots), "ERKStepGetRootInfo"); }, &crossings_);
    t_ = result.t;
    std::copy(sun_.y_data(), sun_.y_data() + n_, x);
    return result;
  }

  void Interpolate(double t, double* x) override {
    CheckFlag(ERKStepGetDky(mem_, t, 0, dky_), "ERKStepGetDky");
    std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, x);
  }

  OdeSolverCounters counters() const override {
    OdeSolverCounters c = accumulated_;
    if (mem_ == nullptr) return c;
    long nst = 0, nfe = 0, netf = 0;
    ERKStepGetNumSteps(mem_, &nst);
    ERKStepGetNumRhsEvals(mem_, &nfe);
    ERKStepGetNumErrTestFails(mem_, &netf);
    c.steps += nst;
    c.rhs_evaluations += nfe;
    c.rejected_steps += netf;
    return c;
  }

 private:
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<ArkodeErkSolver*>(data);
    return self->sun_.Guarded(
        [&] { self->problem_->Derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  static int Roots(double t, N_Vector y, double* g, void* data) {
    auto* self = static_cast<ArkodeErkSolver*>(data);
    return self->sun_.Guarded([&] { self->problem_->Guards(t, N_VGetArrayPointer(y), g); });
  }

  const std::string name_ = "ARKODE ERK (Dormand-Prince 5(4))";  // built once: no allocation per step
  OdeProblem* problem_;
  OdeSolverSettings settings_;
  int n_;
  SundialsResources sun_;
  void* mem_ = nullptr;
  N_Vector dky_ = nullptr;  // dense output
  double t_ = 0.0;
  OdeSolverCounters accumulated_;
  std::vector<int> crossings_;
};

}  // namespace

std::unique_ptr<OdeSolver> MakeArkodeErkSolver(OdeProblem* problem, const OdeSolverSettings& settings) {
  return std::make_unique<ArkodeErkSolver>(problem, settings);
}

}  // namespace safedock::internal
