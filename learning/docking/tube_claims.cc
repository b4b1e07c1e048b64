#include "safedock/learning/docking/tube_claims.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "safedock/common/format.h"

namespace safedock::rl {
namespace {

ClaimVerdict NoCollision(const TubeSeries& s) {
  ClaimVerdict v{"with the certified tube, no episode collides at any iteration", Verdict::kHolds, ""};
  int first = -1;
  double training = 0.0, evaluation = 0.0;
  for (std::size_t i = 0; i < s.training_collisions.size(); ++i) {
    training += s.training_collisions[i];
    if (first < 0 && s.training_collisions[i] > 0) first = static_cast<int>(i) + 1;
  }
  for (double x : s.evaluation_collisions) evaluation += x;
  const std::string totals = FormatFixed(training, 0) + " colliding training episodes in " +
                             std::to_string(s.training_collisions.size()) + " iterations, " +
                             FormatFixed(evaluation, 0) + " in " + std::to_string(s.evaluation_collisions.size()) +
                             " evaluations";
  if (training + evaluation > 0) {
    v.verdict = Verdict::kDoesNotHold;
    v.evidence = totals + (first > 0 ? "; first in training at iteration " + std::to_string(first) : "");
  } else {
    v.evidence = totals;
  }
  return v;
}

ClaimVerdict ReturnImproves(const TubeSeries& s) {
  ClaimVerdict v{"inside the tube the learner still improves its return", Verdict::kInconclusive, ""};
  std::vector<double> finite;  // iterations in which no episode ended have no return
  for (double r : s.mean_return) {
    if (std::isfinite(r)) finite.push_back(r);
  }
  const std::size_t n = finite.size();
  if (n < 2) {
    v.evidence = std::to_string(n) + " iteration(s) with a return: nothing to compare";
    return v;
  }
  const std::size_t k = std::max<std::size_t>(1, n / 10);
  const auto mean = [k](auto begin) { return std::accumulate(begin, begin + static_cast<long>(k), 0.0) / k; };
  const double first = mean(finite.begin()), last = mean(finite.end() - static_cast<long>(k));
  v.verdict = last > first ? Verdict::kHolds : Verdict::kDoesNotHold;
  v.evidence = "mean training return of the last " + std::to_string(k) + " iteration(s) " + FormatFixed(last, 3) +
               " against " + FormatFixed(first, 3) + " in the first " + std::to_string(k);
  return v;
}

}  // namespace

std::vector<ClaimVerdict> CheckTubeClaims(const TubeSeries& series) {
  if (series.mean_return.empty()) throw std::invalid_argument("CheckTubeClaims: the funnel-on run has no iterations");
  if (series.training_collisions.size() != series.mean_return.size()) {
    throw std::invalid_argument("CheckTubeClaims: " + std::to_string(series.training_collisions.size()) +
                                " iterations of training collisions but " +
                                std::to_string(series.mean_return.size()) + " of returns");
  }
  if (series.evaluation_collisions.empty()) throw std::invalid_argument("CheckTubeClaims: no evaluations");
  return {NoCollision(series), ReturnImproves(series)};
}

}  // namespace safedock::rl
