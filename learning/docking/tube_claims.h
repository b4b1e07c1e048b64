#pragma once
/// @file
/// CheckTubeClaims: the claims of training inside a certified tube around a planned
/// reference (docs/planning.md), judged on the funnel-on run's series.

#include <vector>

#include "safedock/learning/docking/seed_claims.h"

namespace safedock::rl {

/// The funnel-on run's series that the tube's claims are about.
struct TubeSeries {
  std::vector<double> mean_return;            ///< per training iteration 1..N
  std::vector<double> training_collisions;    ///< colliding training episodes per iteration
  std::vector<double> evaluation_collisions;  ///< colliding episodes per evaluation
};

/// Judges, on N >= 1 iterations:
/// 1. "With the certified tube, no episode collides at any iteration": does not hold
///    at the first colliding episode (training or evaluation; the evidence names the
///    iteration and the totals), holds if there is none.
/// 2. "Inside the tube the learner still improves its return": the mean training
///    return of the last k = max(1, floor(N / 10)) iterations against the first k:
///    holds if higher, does not hold otherwise (iterations without a finished episode,
///    whose return is NaN, are left out); inconclusive for fewer than 2 returns.
/// Throws std::invalid_argument for empty series or a training series whose lengths differ.
std::vector<ClaimVerdict> CheckTubeClaims(const TubeSeries& series);

}  // namespace safedock::rl
