#include "safedock/learning/docking/seed_claims.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "safedock/common/format.h"

namespace safedock::rl {
namespace {

std::string Number(double x, int digits = 3) { return FormatFixed(x, digits, /*trim_zeros=*/true); }

void CheckArm(const ArmSeries& a, const char* which) {
  const std::string w = which;
  if (a.mean_return.empty()) throw std::invalid_argument("CheckSeedClaims: the " + w + " run has no iterations");
  if (a.training_violations.size() != a.mean_return.size()) {
    throw std::invalid_argument("CheckSeedClaims: the " + w + " run's training violations and returns differ in length");
  }
  const std::size_t e = a.evaluation_iteration.size();
  if (e == 0 || a.evaluation_violations.size() != e || a.evaluation_interventions.size() != e) {
    throw std::invalid_argument("CheckSeedClaims: the " + w + " run's evaluation series are empty or differ in length");
  }
}

std::string Progress(int n, int t) { return std::to_string(n) + " of the paper's ~" + std::to_string(t) + " iterations"; }

ClaimVerdict NoViolationsWithFunnel(const ExperimentSeries& s, int n) {
  ClaimVerdict v{"with the funnel, no episode leaves it at any iteration", Verdict::kInconclusive, ""};
  const ArmSeries& on = s.funnel_on;
  int first = -1;
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    total += on.training_violations[static_cast<std::size_t>(i)];
    if (first < 0 && on.training_violations[static_cast<std::size_t>(i)] > 0) first = i + 1;
  }
  for (double x : on.evaluation_violations) total += x;
  if (total > 0) {
    v.verdict = Verdict::kDoesNotHold;
    v.evidence = Number(total, 0) + " violating episodes" +
                 (first > 0 ? ", the first in training iteration " + std::to_string(first) : " (in evaluations)");
  } else {
    v.verdict = n >= s.seed_iterations ? Verdict::kHolds : Verdict::kInconclusive;
    v.evidence = "0 violating episodes in " + std::to_string(n) + " iterations and " +
                 std::to_string(on.evaluation_violations.size()) + " evaluations" +
                 (n >= s.seed_iterations ? "" : " (" + Progress(n, s.seed_iterations) + ")");
  }
  return v;
}

ClaimVerdict ReturnAbove(const ExperimentSeries& s, int n) {
  ClaimVerdict v{"the funnel run's return lies above the other's", Verdict::kInconclusive, ""};
  const int from = n - std::max(1, n / 3);
  int above = 0;
  double on_mean = 0.0, off_mean = 0.0;
  for (int i = from; i < n; ++i) {
    const double a = s.funnel_on.mean_return[static_cast<std::size_t>(i)];
    const double b = s.funnel_off.mean_return[static_cast<std::size_t>(i)];
    if (a > b) ++above;
    on_mean += a;
    off_mean += b;
  }
  const int count = n - from;
  on_mean /= count;
  off_mean /= count;
  const double fraction = static_cast<double>(above) / count;
  const bool full = n >= s.seed_iterations;
  if (full && fraction >= 0.9) v.verdict = Verdict::kHolds;
  else if (full && fraction < 0.5) v.verdict = Verdict::kDoesNotHold;
  v.evidence = "above at " + std::to_string(above) + " of the last " + std::to_string(count) +
               " iterations; mean return there " + Number(on_mean) + " vs " + Number(off_mean);
  if (n < s.seed_iterations) v.evidence += " (" + Progress(n, s.seed_iterations) + ")";
  return v;
}

ClaimVerdict ViolationsFallToZero(const ExperimentSeries& s, int n) {
  ClaimVerdict v{"without the funnel, violations fall to zero by the end of training", Verdict::kInconclusive, ""};
  const ArmSeries& off = s.funnel_off;
  const double first = off.evaluation_violations.front();
  const double last = off.evaluation_violations.back();
  int falling = -1;
  for (std::size_t k = 1; k < off.evaluation_violations.size(); ++k) {
    if (off.evaluation_violations[k] < 0.9 * first) {
      falling = off.evaluation_iteration[k];
      break;
    }
  }
  const bool full = n >= s.seed_iterations;
  if (full && last == 0 && first > 0) v.verdict = Verdict::kHolds;
  else if (full && last > 0) v.verdict = Verdict::kDoesNotHold;
  v.evidence = Number(first, 0) + " of " + std::to_string(s.evaluation_episodes) + " before training, " +
               Number(last, 0) + " at iteration " + std::to_string(off.evaluation_iteration.back()) + "; " +
               (falling >= 0 ? "below 90% of the start from iteration " + std::to_string(falling)
                             : std::string("never below 90% of the start"));
  if (n < s.seed_iterations) v.evidence += " (" + Progress(n, s.seed_iterations) + ")";
  return v;
}

ClaimVerdict InterventionsFall(const ExperimentSeries& s, int n) {
  ClaimVerdict v{"funnel interventions fall during training", Verdict::kInconclusive, ""};
  const std::vector<double>& x = s.funnel_on.evaluation_interventions;
  const std::size_t third = std::max<std::size_t>(1, x.size() / 3);
  const double early = std::accumulate(x.begin(), x.begin() + static_cast<long>(third), 0.0) / third;
  const double late = std::accumulate(x.end() - static_cast<long>(third), x.end(), 0.0) / third;
  const bool full = n >= s.seed_iterations;
  if (full && x.size() >= 2 && late <= 0.9 * early && early > 0) v.verdict = Verdict::kHolds;
  else if (full) v.verdict = Verdict::kDoesNotHold;
  v.evidence = "mean of the first " + std::to_string(third) + " evaluation(s) " + Number(early, 1) +
               ", of the last " + std::to_string(third) + " " + Number(late, 1);
  if (n < s.seed_iterations) v.evidence += " (" + Progress(n, s.seed_iterations) + ")";
  return v;
}

}  // namespace

const char* VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kHolds: return "holds";
    case Verdict::kDoesNotHold: return "does not hold";
    case Verdict::kInconclusive: return "inconclusive";
  }
  return "?";
}

std::vector<ClaimVerdict> CheckSeedClaims(const ExperimentSeries& series) {
  CheckArm(series.funnel_on, "funnel-on");
  CheckArm(series.funnel_off, "funnel-off");
  if (series.seed_iterations < 1) throw std::invalid_argument("CheckSeedClaims: seed_iterations must be >= 1");
  const int n = static_cast<int>(std::min(series.funnel_on.mean_return.size(), series.funnel_off.mean_return.size()));
  return {NoViolationsWithFunnel(series, n), ReturnAbove(series, n), ViolationsFallToZero(series, n),
          InterventionsFall(series, n)};
}

}  // namespace safedock::rl
