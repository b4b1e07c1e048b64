// CVODE (SUNDIALS 6.4.1) behind the OdeSolver interface.
//
// 6.4.1 quirks handled here (fixed upstream only in 6.6-6.7):
// - a stop time is forgotten once reached, so it is set before every CVode() call,
//   and on CV_TSTOP_RETURN the returned time is checked against it;
// - CVodeReInit() resets the statistics counters, so they are accumulated here;
// - after a restart at a handled root the same root can be reported again; the
//   Simulator filters it (see simulator.cc).
// CVODE's own difference-quotient Jacobian allocates an N_Vector header per call;
// ours (same formula, see Jacobian()) uses CVODE's work vectors and allocates nothing.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "safedock/diagrams/integrators/ode_solver.h"
#include "safedock/diagrams/integrators/sundials_support.h"

namespace safedock::internal {
namespace {

class CvodeSolver final : public OdeSolver {
 public:
  CvodeSolver(OdeProblem* problem, const OdeSolverSettings& settings, bool bdf)
      : problem_(problem), name_(bdf ? "CVODE BDF" : "CVODE Adams"), settings_(settings), bdf_(bdf), n_(problem->size()), sun_(n_),
        crossings_(problem->num_guards(), 0) {
    mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, sun_.context());
    if (mem_ == nullptr) throw OdeSolverError("CVodeCreate failed");
    dky_ = N_VNew_Serial(n_ > 0 ? n_ : 1, sun_.context());
    if (dky_ == nullptr) throw OdeSolverError("N_VNew_Serial failed");
  }

  ~CvodeSolver() override {
    CVodeFree(&mem_);
    N_VDestroy(dky_);
    if (nls_ != nullptr) SUNNonlinSolFree(nls_);
    if (ls_ != nullptr) SUNLinSolFree(ls_);
    if (A_ != nullptr) SUNMatDestroy(A_);
  }

  std::string name() const override { return name_; }

  void Reset(double t0, const double* x0) override {
    std::copy(x0, x0 + n_, sun_.y_data());
    t_ = t0;
    if (!initialised_) {
      CheckFlag(CVodeInit(mem_, &CvodeSolver::Rhs, t0, sun_.y()), "CVodeInit");
      CheckFlag(CVodeSetUserData(mem_, this), "CVodeSetUserData");
      CheckFlag(CVodeSetErrHandlerFn(mem_, &SundialsResources::ErrorHandler, &sun_), "CVodeSetErrHandlerFn");
      CheckFlag(CVodeSStolerances(mem_, settings_.rtol, settings_.atol), "CVodeSStolerances");
      CheckFlag(CVodeSetMaxNumSteps(mem_, 100000), "CVodeSetMaxNumSteps");
      if (settings_.max_step > 0) CheckFlag(CVodeSetMaxStep(mem_, settings_.max_step), "CVodeSetMaxStep");
      if (settings_.min_step > 0) CheckFlag(CVodeSetMinStep(mem_, settings_.min_step), "CVodeSetMinStep");
      if (bdf_) {
        A_ = SUNDenseMatrix(n_, n_, sun_.context());
        ls_ = SUNLinSol_Dense(sun_.y(), A_, sun_.context());
        if (A_ == nullptr || ls_ == nullptr) throw OdeSolverError("CVODE dense linear solver allocation failed");
        CheckFlag(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
        CheckFlag(CVodeSetJacFn(mem_, &CvodeSolver::Jacobian), "CVodeSetJacFn");
      } else {
        nls_ = SUNNonlinSol_FixedPoint(sun_.y(), 0, sun_.context());
        if (nls_ == nullptr) throw OdeSolverError("SUNNonlinSol_FixedPoint failed");
        CheckFlag(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
      }
      const int ng = problem_->num_guards();
      if (ng > 0) {
        CheckFlag(CVodeRootInit(mem_, ng, &CvodeSolver::Roots), "CVodeRootInit");
        std::vector<int> dirs = problem_->guard_directions();
        CheckFlag(CVodeSetRootDirection(mem_, dirs.data()), "CVodeSetRootDirection");
        CheckFlag(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
      }
      initialised_ = true;
    } else {
      accumulated_ = counters();  // CVodeReInit zeroes CVODE's own counters
      ++accumulated_.restarts;
      // The first step after a restart is estimated afresh (order 1): reusing the
      // last step size fails the error test repeatedly there.
      CheckFlag(CVodeReInit(mem_, t0, sun_.y()), "CVodeReInit");
    }
  }

  OdeStepResult Step(double t_stop, double* x) override {
    CheckFlag(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
    double t_reached = t_;
    const int flag = CVode(mem_, t_stop, sun_.y(), &t_reached, CV_ONE_STEP);
    sun_.AfterCall(flag, &CVodeGetReturnFlagName, name_, t_reached);
    const OdeStepResult result = ClassifyStep(
        flag == CV_TSTOP_RETURN, flag == CV_ROOT_RETURN, t_reached, t_stop, name_,
        [this](int* roots) { CheckFlag(CVodeGetRootInfo(mem_, roots), "CVodeGetRootInfo"); }, &crossings_);
    t_ = result.t;
    std::copy(sun_.y_data(), sun_.y_data() + n_, x);
    return result;
  }

  void Interpolate(double t, double* x) override {
    CheckFlag(CVodeGetDky(mem_, t, 0, dky_), "CVodeGetDky");
    std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, x);
  }

  OdeSolverCounters counters() const override {
    OdeSolverCounters c = accumulated_;
    if (!initialised_) return c;
    long nst = 0, nfe = 0, netf = 0, ncfn = 0, nfels = 0, nje = 0;
    CVodeGetNumSteps(mem_, &nst);
    CVodeGetNumRhsEvals(mem_, &nfe);
    CVodeGetNumErrTestFails(mem_, &netf);
    CVodeGetNumNonlinSolvConvFails(mem_, &ncfn);
    if (bdf_) {
      CVodeGetNumLinRhsEvals(mem_, &nfels);
      CVodeGetNumJacEvals(mem_, &nje);
    }
    c.steps += nst;
    c.rhs_evaluations += nfe + nfels;
    c.rejected_steps += netf + ncfn;
    c.jacobian_evaluations += nje;
    return c;
  }

 private:
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<CvodeSolver*>(data);
    return self->sun_.Guarded(
        [&] { self->problem_->Derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
  }
  // Dense difference-quotient Jacobian, column by column, with CVODE's increments:
  // inc_j = max(sqrt(uround) |y_j|, min_inc / w_j), min_inc = 1000 |h| uround n ||f||_w.
  static int Jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* data, N_Vector tmp1, N_Vector tmp2,
                      N_Vector tmp3) {
    auto* self = static_cast<CvodeSolver*>(data);
    return self->sun_.Guarded([&] {
      const int n = self->n_;
      double h = 0.0;
      CheckFlag(CVodeGetCurrentStep(self->mem_, &h), "CVodeGetCurrentStep");
      CheckFlag(CVodeGetErrWeights(self->mem_, tmp3), "CVodeGetErrWeights");
      const double* w = N_VGetArrayPointer(tmp3);
      const double* f = N_VGetArrayPointer(fy);
      double* yp = N_VGetArrayPointer(tmp1);
      double* fp = N_VGetArrayPointer(tmp2);
      const double* y0 = N_VGetArrayPointer(y);
      constexpr double uround = std::numeric_limits<double>::epsilon();
      const double srur = std::sqrt(uround);
      double fnorm = 0.0;
      for (int i = 0; i < n; ++i) fnorm += (f[i] * w[i]) * (f[i] * w[i]);
      fnorm = std::sqrt(fnorm / n);
      const double min_inc = fnorm != 0.0 ? 1000.0 * std::abs(h) * uround * n * fnorm : 1.0;
      std::copy(y0, y0 + n, yp);
      for (int j = 0; j < n; ++j) {
        const double inc = std::max(srur * std::abs(y0[j]), min_inc / w[j]);
        yp[j] = y0[j] + inc;
        self->problem_->Derivatives(t, yp, fp);
        yp[j] = y0[j];
        double* column = SUNDenseMatrix_Column(J, j);
        for (int i = 0; i < n; ++i) column[i] = (fp[i] - f[i]) / inc;
      }
    });
  }
  static int Roots(double t, N_Vector y, double* g, void* data) {
    auto* self = static_cast<CvodeSolver*>(data);
    return self->sun_.Guarded([&] { self->problem_->Guards(t, N_VGetArrayPointer(y), g); });
  }

  OdeProblem* problem_;
  const std::string name_;  // built once: no allocation per step
  OdeSolverSettings settings_;
  bool bdf_;
  int n_;
  SundialsResources sun_;
  void* mem_ = nullptr;
  N_Vector dky_ = nullptr;  // dense output
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  bool initialised_ = false;
  double t_ = 0.0;
  OdeSolverCounters accumulated_;
  std::vector<int> crossings_;
};

}  // namespace

std::unique_ptr<OdeSolver> MakeCvodeSolver(OdeProblem* problem, const OdeSolverSettings& settings, bool bdf) {
  return std::make_unique<CvodeSolver>(problem, settings, bdf);
}

}  // namespace safedock::internal
