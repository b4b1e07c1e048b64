// Classical fixed-step Runge-Kutta 4 behind the OdeSolver interface. A guard
// crossing inside a step is bracketed by bisection on the step length: the state at
// an intermediate time is the RK4 step of that length from the step's start, the
// method's own solution there.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "safedock/diagrams/integrators/ode_solver.h"

namespace safedock::internal {
namespace {

bool Crossed(double before, double after, int direction) {
  const bool rising = before < 0.0 && after >= 0.0;
  const bool falling = before > 0.0 && after <= 0.0;
  return direction > 0 ? rising : direction < 0 ? falling : (rising || falling);
}

class Rk4Solver final : public OdeSolver {
 public:
  Rk4Solver(OdeProblem* problem, const OdeSolverSettings& settings)
      : problem_(problem), n_(problem->size()), ng_(problem->num_guards()),
        h_(n_ == 0 ? std::numeric_limits<double>::infinity() : settings.fixed_step),
        tolerance_(settings.witness_tolerance), x_start_(n_), x_save_(n_), x_(n_), k1_(n_), k2_(n_), k3_(n_), k4_(n_), tmp_(n_),
        x_new_(n_), x_mid_(n_), g_(ng_), g_new_(ng_), g_mid_(ng_), crossings_(ng_, 0) {
    if (!(h_ > 0.0)) throw std::invalid_argument("RK4 needs a fixed step > 0");
    if (!(tolerance_ > 0.0)) throw std::invalid_argument("RK4 needs a witness tolerance > 0");
  }

  std::string name() const override { return "RK4 (fixed step)"; }

  void Reset(double t0, const double* x0) override {
    if (initialised_) ++counters_.restarts;
    initialised_ = true;
    t_ = t0;
    x_ = Eigen::Map<const Eigen::VectorXd>(x0, n_);
    if (ng_ > 0) problem_->Guards(t_, x_.data(), g_.data());
  }

  OdeStepResult Step(double t_stop, double* x) override {
    t_start_ = t_;
    x_start_ = x_;
    double h = std::min(h_, t_stop - t_);
    // Land exactly on the stop time rather than leave a sliver of a step.
    if (t_stop - (t_ + h) <= 1e-12 * std::max(1.0, std::abs(t_stop))) h = t_stop - t_;
    RkStep(h, &x_new_);
    ++counters_.steps;
    OdeStepResult result;
    std::fill(crossings_.begin(), crossings_.end(), 0);
    const std::vector<int>& dirs = problem_->guard_directions();
    if (ng_ > 0) {
      problem_->Guards(t_ + h, x_new_.data(), g_new_.data());
      if (AnyCrossing(g_new_, dirs)) {
        double lo = 0.0, hi = h;
        while (hi - lo > tolerance_) {
          const double mid = 0.5 * (lo + hi);
          RkStep(mid, &x_mid_);
          problem_->Guards(t_ + mid, x_mid_.data(), g_mid_.data());
          if (AnyCrossing(g_mid_, dirs)) {
            hi = mid;
            x_new_ = x_mid_;
            g_new_ = g_mid_;
          } else {
            lo = mid;
          }
        }
        for (int i = 0; i < ng_; ++i) {
          if (Crossed(g_[i], g_new_[i], dirs[i])) crossings_[i] = g_new_[i] > g_[i] ? 1 : -1;
        }
        result.root_found = true;
        h = hi;
      }
    }
    const double t_new = (h == t_stop - t_) ? t_stop : t_ + h;
    result.reached_stop = !result.root_found && t_new == t_stop;
    t_ = t_new;
    x_ = x_new_;
    if (ng_ > 0) g_ = g_new_;
    std::copy(x_.data(), x_.data() + n_, x);
    result.t = t_;
    result.crossings = &crossings_;
    return result;
  }

  // The method's own solution at t: the RK4 step of length t - t_start from the
  // last step's start.
  void Interpolate(double t, double* x) override {
    if (n_ == 0) return;
    const double t_end = t_;
    x_save_ = x_;
    t_ = t_start_;
    x_ = x_start_;
    RkStep(t - t_start_, &x_mid_);
    t_ = t_end;
    x_ = x_save_;
    std::copy(x_mid_.data(), x_mid_.data() + n_, x);
  }

  OdeSolverCounters counters() const override { return counters_; }

 private:
  bool AnyCrossing(const Eigen::VectorXd& g_after, const std::vector<int>& dirs) const {
    for (int i = 0; i < ng_; ++i) if (Crossed(g_[i], g_after[i], dirs[i])) return true;
    return false;
  }

  // out = RK4 step of length h from (t_, x_).
  void RkStep(double h, Eigen::VectorXd* out) {
    if (n_ == 0) return;
    problem_->Derivatives(t_, x_.data(), k1_.data());
    tmp_ = x_ + (0.5 * h) * k1_;
    problem_->Derivatives(t_ + 0.5 * h, tmp_.data(), k2_.data());
    tmp_ = x_ + (0.5 * h) * k2_;
    problem_->Derivatives(t_ + 0.5 * h, tmp_.data(), k3_.data());
    tmp_ = x_ + h * k3_;
    problem_->Derivatives(t_ + h, tmp_.data(), k4_.data());
    *out = x_ + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    counters_.rhs_evaluations += 4;
  }

  OdeProblem* problem_;
  int n_, ng_;
  double h_, tolerance_;
  bool initialised_ = false;
  double t_ = 0.0, t_start_ = 0.0;
  Eigen::VectorXd x_start_, x_save_;
  Eigen::VectorXd x_, k1_, k2_, k3_, k4_, tmp_, x_new_, x_mid_;
  Eigen::VectorXd g_, g_new_, g_mid_;
  std::vector<int> crossings_;
  OdeSolverCounters counters_;
};

}  // namespace

std::unique_ptr<OdeSolver> MakeRk4Solver(OdeProblem* problem, const OdeSolverSettings& settings) {
  return std::make_unique<Rk4Solver>(problem, settings);
}

}  // namespace safedock::internal
