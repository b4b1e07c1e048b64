// Dormand-Prince 5(4) with Hairer's dense output, written here (no SUNDIALS) so that
// the guarded loop's hot path is compiled with the project's flags and shares one
// evaluation per step between the method, the witnesses and the per-step publishes:
// the last stage of an accepted step is f(t1, x1) (first same as last), so when the
// Simulator evaluates the guards and publishes at (t1, x1) its context is already
// there and every output is cached.
//
// - Step size: Hairer and Wanner's DOPRI5 controller (the local error in the RMS
//   norm weighted by atol + rtol max(|x0|, |x1|), PI control with beta = 0.04).
// - Witnesses: the guards are sampled at the stages c = 3/10 and 4/5 and at the end
//   of every step, all at states the step evaluates anyway (a sign change at a
//   stage is confirmed on the dense output), so no excursion of a guard that lasts
//   longer than half a step goes unseen unless it is smaller than the stage's error
//   (when a stage's guards cannot be evaluated, the dense output's middle is used);
//   a crossing is located by the Illinois method on the dense output (order 4) to
//   100 ulps of t and reported at the first point past it.
// - Restarts: a restart where the method stopped, from the state it reached (an
//   event that changed only discrete state or inputs, e.g. a policy sample), keeps
//   the step size and costs one evaluation; any other restart, and one before the
//   first accepted step (the estimate used the inputs before the event), estimates
//   the first step afresh (Hairer's initial step), as after a bounce of a ball.
// - A RecoverableEvaluationError in a stage rejects the step (h /= 4); below
//   min_step the block's exception leaves with the method's verdict appended.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/diagrams/integrators/ode_solver.h"
#include "safedock/systems/framework/recoverable_evaluation_error.h"

namespace safedock::internal {
namespace {

// The Dormand-Prince tableau, the error weights e = b - b_hat and Hairer's dense
// output coefficients.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784, a76 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

bool Crossed(double before, double after, int direction) {
  const bool rising = before < 0.0 && after >= 0.0;
  const bool falling = before > 0.0 && after <= 0.0;
  return direction > 0 ? rising : direction < 0 ? falling : (rising || falling);
}

class Dopri5Solver final : public OdeSolver {
 public:
  Dopri5Solver(OdeProblem* problem, const OdeSolverSettings& settings)
      : problem_(problem), settings_(settings), n_(problem->size()), ng_(problem->num_guards()), y_(n_), y1_(n_),
        tmp_(n_), err_(n_), g0_(ng_), g1_(ng_), ga_(ng_), gb_(ng_), gm_(ng_), gp_(ng_), gs3_(ng_), gs4_(ng_), crossings_(ng_, 0) {
    for (auto& k : k_) k.resize(n_);
    for (auto& r : dense_) r.resize(n_);
  }

  std::string name() const override { return name_; }

  void Reset(double t0, const double* x0) override {
    const Eigen::Map<const Eigen::VectorXd> x(x0, n_);
    // Where the method stopped, from the state it reached: keep the step size, if it
    // is one the method chose by stepping. A step size only estimated (no step
    // accepted since) was estimated with the old inputs: estimate it again, so that an
    // event at the start time (a policy's first sample) leaves no trace of the inputs
    // before it.
    const bool warm = initialised_ && stepped_ && t0 == t_ && x == y_;
    if (initialised_) ++counters_.restarts;
    initialised_ = true;
    pending_ = false;
    t_ = t0;
    y_ = x;
    Evaluate(t_, y_, &k_[0]);
    if (!warm || !(h_ > 0.0)) {
      stepped_ = false;
      h_ = InitialStep();
      Evaluate(t_, y_, &k_[0]);  // the probe moved the context: back to (t0, x0)
    }
    if (ng_ > 0) problem_->Guards(t_, y_.data(), g0_.data());
  }

  OdeStepResult Step(double t_stop, double* x) override {
    if (pending_) return FinishPendingStep(t_stop, x);
    AcceptOneStep(t_stop);
    std::fill(crossings_.begin(), crossings_.end(), 0);
    if (ng_ > 0 && (stage_hints_ ? SearchStepCrossing() : SearchCrossing(t0_))) return LocateRoot(x);
    return Finish(t_stop, x);
  }

  void Interpolate(double t, double* x) override {
    const double theta = h_used_ > 0.0 ? (t - t0_) / h_used_ : 1.0;
    Eigen::Map<Eigen::VectorXd> out(x, n_);
    DenseAt(theta, out);
  }

  OdeSolverCounters counters() const override { return counters_; }

 private:
  void Evaluate(double t, const Eigen::VectorXd& y, Eigen::VectorXd* f) {
    ++counters_.rhs_evaluations;
    problem_->Derivatives(t, y.data(), f->data());
  }

  double Norm(const Eigen::VectorXd& v, const Eigen::VectorXd& scale_a, const Eigen::VectorXd& scale_b) const {
    double sum = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double sk = settings_.atol + settings_.rtol * std::max(std::abs(scale_a[i]), std::abs(scale_b[i]));
      sum += (v[i] / sk) * (v[i] / sk);
    }
    return n_ > 0 ? std::sqrt(sum / n_) : 0.0;
  }

  double MaxStep() const {
    return settings_.max_step > 0.0 ? settings_.max_step : std::numeric_limits<double>::infinity();
  }

  // Hairer's starting step for order 5 (one extra evaluation).
  double InitialStep() {
    const double dnf = Norm(k_[0], y_, y_), dny = Norm(y_, y_, y_);
    double h = (dnf <= 1e-5 || dny <= 1e-5) ? 1e-6 : 0.01 * dny / dnf;
    h = std::min(h, MaxStep());
    for (int attempt = 0; attempt < 20; ++attempt, h *= 0.1) {
      tmp_ = y_ + h * k_[0];
      try {
        Evaluate(t_ + h, tmp_, &k_[1]);
      } catch (const RecoverableEvaluationError&) {
        continue;  // outside the domain already: try a shorter probe
      }
      err_ = k_[1] - k_[0];
      const double der2 = Norm(err_, y_, y_) / h;
      const double der12 = std::max(der2, dnf);
      const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 0.2);
      return std::min({100.0 * h, h1, MaxStep()});
    }
    return std::max(settings_.min_step, 1e-12);
  }

  // Stages 2..7 of a step of length h from (t_, y_); y1_ and the error norm.
  double TrialStep(double h) {
    const double t = t_;
    auto& k = k_;
    tmp_ = y_ + h * (a21 * k[0]);
    Evaluate(t + c2 * h, tmp_, &k[1]);
    tmp_ = y_ + h * (a31 * k[0] + a32 * k[1]);
    Evaluate(t + c3 * h, tmp_, &k[2]);
    StageGuards(t + c3 * h, &gs3_);
    tmp_ = y_ + h * (a41 * k[0] + a42 * k[1] + a43 * k[2]);
    Evaluate(t + c4 * h, tmp_, &k[3]);
    StageGuards(t + c4 * h, &gs4_);
    tmp_ = y_ + h * (a51 * k[0] + a52 * k[1] + a53 * k[2] + a54 * k[3]);
    Evaluate(t + c5 * h, tmp_, &k[4]);
    tmp_ = y_ + h * (a61 * k[0] + a62 * k[1] + a63 * k[2] + a64 * k[3] + a65 * k[4]);
    Evaluate(t + h, tmp_, &k[5]);
    y1_ = y_ + h * (a71 * k[0] + a73 * k[2] + a74 * k[3] + a75 * k[4] + a76 * k[5]);
    Evaluate(t + h, y1_, &k[6]);  // last: the context is left at the step's end
    err_ = h * (e1 * k[0] + e3 * k[2] + e4 * k[3] + e5 * k[4] + e6 * k[5] + e7 * k[6]);
    return Norm(err_, y_, y1_);
  }

  // The guards at a stage's state (tmp_), where the context is already evaluated:
  // hints of a crossing inside the step, almost free. A guard that cannot be
  // evaluated there (a stage may lie where the solution never goes) voids the hints.
  void StageGuards(double t, Eigen::VectorXd* g) {
    if (ng_ == 0) return;
    try {
      problem_->Guards(t, tmp_.data(), g->data());
    } catch (const std::exception&) {
      stage_hints_ = false;
    }
  }

  // Takes one accepted step toward t_stop (never past it): y1_ at t1_, dense output.
  void AcceptOneStep(double t_stop) {
    bool rejected = false;
    while (true) {
      const double remaining = t_stop - t_;
      double h = std::min(h_, MaxStep());
      const bool to_stop = h >= remaining - 1e-12 * std::max(1.0, std::abs(t_stop));
      if (to_stop) h = remaining;
      if (h < settings_.min_step && !to_stop) Fail("the step fell below min_step", nullptr);
      double err = 0.0;
      stage_hints_ = true;
      try {
        err = TrialStep(h);
      } catch (RecoverableEvaluationError& e) {
        ++counters_.rejected_steps;
        h_ = 0.25 * h;
        rejected = true;
        if (h_ < settings_.min_step) Fail("a block could not be evaluated down to min_step", &e);
        continue;
      }
      // Hairer's PI controller: fac = err^0.17 / facold^0.04 / 0.9, new h = h / fac,
      // growing at most 5x and shrinking at most 10x per step.
      const double fac11 = std::pow(std::max(err, 1e-16), 0.17);
      if (err > 1.0) {
        ++counters_.rejected_steps;
        h_ = h / std::min(10.0, fac11 / 0.9);
        rejected = true;
        continue;
      }
      double fac = std::clamp(fac11 / std::pow(facold_, 0.04) / 0.9, 0.2, 10.0);
      double h_next = h / fac;
      if (rejected) h_next = std::min(h_next, h);
      if (to_stop) h_next = std::max(h_next, std::min(h_, MaxStep()));  // a truncated step says little
      facold_ = std::max(err, 1e-4);
      Accept(h, to_stop ? t_stop : t_ + h, h_next);
      return;
    }
  }

  void Accept(double h, double t1, double h_next) {
    ++counters_.steps;
    auto& k = k_;
    dense_[0] = y_;
    dense_[1] = y1_ - y_;
    dense_[2] = h * k[0] - dense_[1];
    dense_[3] = dense_[1] - h * k[6] - dense_[2];
    dense_[4] = h * (d1 * k[0] + d3 * k[2] + d4 * k[3] + d5 * k[4] + d6 * k[5] + d7 * k[6]);
    t0_ = t_;
    t1_ = t1;
    h_used_ = h;
    h_ = h_next;
    stepped_ = true;
  }

  // y(t0 + theta h) of the last accepted step.
  template <class Out>
  void DenseAt(double theta, Out& out) const {
    const double s = 1.0 - theta;
    out = dense_[0] + theta * (dense_[1] + s * (dense_[2] + theta * (dense_[3] + s * dense_[4])));
  }

  bool AnyCrossing(const Eigen::VectorXd& before, const Eigen::VectorXd& after) const {
    const std::vector<int>& dirs = problem_->guard_directions();
    for (int i = 0; i < ng_; ++i) {
      if (Crossed(before[i], after[i], dirs[i])) return true;
    }
    return false;
  }

  // Guards at t of the last step's dense output, into g; the state into tmp_.
  void GuardsAt(double t, Eigen::VectorXd* g) {
    DenseAt((t - t0_) / h_used_, tmp_);
    problem_->Guards(t, tmp_.data(), g->data());
  }

  // Whether a guard crosses in the last step, given g0_ at its start. The guards at
  // the stages c = 3/10 and 4/5 (approximations of the solution there) are hints: a
  // sign change they show is checked on the dense output at that time. With the
  // exact end, samples at most half a step apart: an excursion of a guard longer
  // than that is seen unless it is smaller than the stage's error. On a crossing,
  // [ta_, tb_] brackets the first one.
  bool SearchStepCrossing() {
    double tp = t0_;
    gp_ = g0_;
    const double stage_times[2] = {t0_ + c3 * h_used_, t0_ + c4 * h_used_};
    const Eigen::VectorXd* stage_guards[2] = {&gs3_, &gs4_};
    for (int s = 0; s < 2; ++s) {
      if (!AnyCrossing(gp_, *stage_guards[s])) continue;
      GuardsAt(stage_times[s], &gm_);
      if (AnyCrossing(gp_, gm_)) {
        Bracket(tp, gp_, stage_times[s], gm_);
        return true;
      }
      tp = stage_times[s];
      gp_ = gm_;
    }
    problem_->Guards(t1_, y1_.data(), g1_.data());  // shares the last stage's evaluation
    if (AnyCrossing(gp_, g1_)) {
      Bracket(tp, gp_, t1_, g1_);
      return true;
    }
    g0_ = g1_;
    return false;
  }

  // Whether a guard crosses in (ta, t1_] of the last step, given g0_ at ta: the
  // guards are sampled at the middle of that interval and at its end, so an
  // excursion that lasts longer than half of it is never missed. On a crossing,
  // [ta_, tb_] brackets the first one, with guards ga_ and gb_ there. Ends with the
  // context at (t1_, y1_) when there is none.
  bool SearchCrossing(double ta) {
    const double tm = 0.5 * (ta + t1_);
    GuardsAt(tm, &gm_);
    if (AnyCrossing(g0_, gm_)) {
      Bracket(ta, g0_, tm, gm_);
      return true;
    }
    problem_->Guards(t1_, y1_.data(), g1_.data());
    if (AnyCrossing(gm_, g1_)) {
      Bracket(tm, gm_, t1_, g1_);
      return true;
    }
    g0_ = g1_;
    return false;
  }

  void Bracket(double ta, const Eigen::VectorXd& ga, double tb, const Eigen::VectorXd& gb) {
    ta_ = ta;
    tb_ = tb;
    ga_ = ga;
    gb_ = gb;
  }

  // Illinois on the dense output inside the bracket [ta_, tb_] down to 100 ulps;
  // reports the first point past the crossing and leaves the rest of the step pending.
  OdeStepResult LocateRoot(double* x) {
    double ta = ta_, tb = tb_;
    const double ttol = 100.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t1_), h_used_);
    int kept = 0;  // +1: the last iteration moved ta, -1: it moved tb
    double weight_a = 1.0, weight_b = 1.0;
    while (tb - ta > ttol) {
      const int i = LeadingGuard(ga_, gb_);
      const double fa = weight_a * ga_[i], fb = weight_b * gb_[i];
      double tm = fa != fb ? tb - fb * (tb - ta) / (fb - fa) : 0.5 * (ta + tb);
      const double margin = 0.01 * (tb - ta) + 0.5 * ttol;
      tm = std::clamp(std::isfinite(tm) ? tm : 0.5 * (ta + tb), ta + margin, tb - margin);
      GuardsAt(tm, &gm_);
      if (AnyCrossing(ga_, gm_)) {
        tb = tm;
        gb_ = gm_;
        weight_a = kept == -1 ? 0.5 * weight_a : 1.0;  // Illinois: tb moved twice, halve f(ta)
        weight_b = 1.0;
        kept = -1;
      } else {
        ta = tm;
        ga_ = gm_;
        weight_b = kept == 1 ? 0.5 * weight_b : 1.0;
        weight_a = 1.0;
        kept = 1;
      }
    }
    return ReportRoot(tb, x);
  }

  // The guard whose linear estimate crosses first in [a, b] (one that crosses).
  int LeadingGuard(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const std::vector<int>& dirs = problem_->guard_directions();
    int best = 0;
    double best_fraction = 2.0;
    for (int i = 0; i < ng_; ++i) {
      if (!Crossed(a[i], b[i], dirs[i])) continue;
      const double fraction = a[i] / (a[i] - b[i]);
      if (fraction < best_fraction) {
        best_fraction = fraction;
        best = i;
      }
    }
    return best;
  }

  OdeStepResult ReportRoot(double tb, double* x) {
    const std::vector<int>& dirs = problem_->guard_directions();
    for (int i = 0; i < ng_; ++i) {
      if (Crossed(ga_[i], gb_[i], dirs[i])) crossings_[i] = gb_[i] > ga_[i] ? 1 : -1;
    }
    // Evaluated last at tb, so the context is at the reported point (and g0_ past
    // the crossing, for the rest of the step).
    GuardsAt(tb, &g0_);
    t_ = tb;
    y_ = tmp_;
    pending_ = true;
    std::copy(y_.data(), y_.data() + n_, x);
    OdeStepResult result;
    result.t = tb;
    result.root_found = true;
    result.crossings = &crossings_;
    return result;
  }

  // No restart after a reported root (the Simulator ignored it): the rest of the step.
  OdeStepResult FinishPendingStep(double t_stop, double* x) {
    pending_ = false;
    if (t_stop < t1_) {  // the stop moved before the step's end: continue from the root
      Reset(t_, y_.data());
      return Step(t_stop, x);
    }
    std::fill(crossings_.begin(), crossings_.end(), 0);
    if (SearchCrossing(t_)) return LocateRoot(x);
    return Finish(t_stop, x);
  }

  OdeStepResult Finish(double t_stop, double* x) {
    t_ = t1_;
    y_ = y1_;
    std::swap(k_[0], k_[6]);  // first same as last
    std::copy(y_.data(), y_.data() + n_, x);
    OdeStepResult result;
    result.t = t_;
    result.reached_stop = t_ == t_stop;
    result.crossings = &crossings_;
    return result;
  }

  [[noreturn]] void Fail(const char* why, RecoverableEvaluationError* block_error) {
    std::ostringstream verdict;
    verdict << " (" << name_ << " gave up at t = " << t_ << ": " << why << ", " << settings_.min_step << " s)";
    if (block_error != nullptr) {
      block_error->AppendContext(verdict.str());
      throw;
    }
    throw OdeSolverError(name_ + verdict.str());
  }

  const std::string name_ = "DOPRI5 (Dormand-Prince 5(4), dense output)";  // built once
  OdeProblem* problem_;
  OdeSolverSettings settings_;
  int n_, ng_;
  bool initialised_ = false;
  bool stepped_ = false;  // a step was accepted since the step size was last estimated
  bool pending_ = false;  // a root was reported inside the last step; its end is t1_
  double t_ = 0.0, h_ = 0.0, facold_ = 1e-4;
  double t0_ = 0.0, t1_ = 0.0, h_used_ = 0.0;  // the last accepted step
  Eigen::VectorXd y_, y1_, tmp_, err_;
  Eigen::VectorXd k_[7];
  Eigen::VectorXd dense_[5];
  Eigen::VectorXd g0_, g1_, ga_, gb_, gm_, gp_, gs3_, gs4_;
  bool stage_hints_ = false;  // gs3_ and gs4_ hold the last trial step's stage guards
  double ta_ = 0.0, tb_ = 0.0;  // bracket of a crossing
  std::vector<int> crossings_;
  OdeSolverCounters counters_;
};

}  // namespace

std::unique_ptr<OdeSolver> MakeDopri5Solver(OdeProblem* problem, const OdeSolverSettings& settings) {
  return std::make_unique<Dopri5Solver>(problem, settings);
}

}  // namespace safedock::internal
