#pragma once
/// @file
/// CheckSeedClaims: the seed paper's four claims about training with and without the
/// funnel controller, judged on the whole series of an experiment.

#include <string>
#include <vector>

namespace safedock::rl {

/// One arm's (funnel on or off) series from progress.csv and evaluation.csv.
struct ArmSeries {
  std::vector<double> mean_return;          ///< per training iteration 1..N
  std::vector<double> training_violations;  ///< violating training episodes per iteration
  std::vector<int> evaluation_iteration;    ///< the iterations evaluated (0 = before training)
  std::vector<double> evaluation_violations;     ///< violating episodes per evaluation
  std::vector<double> evaluation_interventions;  ///< funnel interventions per evaluation
};

/// Both arms of an experiment (one training seed each, or means over seeds).
struct ExperimentSeries {
  ArmSeries funnel_on;
  ArmSeries funnel_off;
  int evaluation_episodes = 100;  ///< episodes per evaluation
  /// The length the seed's claims refer to: its figures run to about 500 iterations,
  /// and it reports the funnel-off violations falling only after about 350.
  int seed_iterations = 500;
};

/// "holds", "does not hold" or "inconclusive".
enum class Verdict { kHolds, kDoesNotHold, kInconclusive };

/// The verdict's name as the report writes it.
const char* VerdictName(Verdict verdict);

/// One claim, its verdict and the numbers that decide it.
struct ClaimVerdict {
  std::string claim;
  Verdict verdict = Verdict::kInconclusive;
  std::string evidence;
};

/// Judges the seed's claims on the whole series (N = iterations run, the shorter
/// arm's; T = seed_iterations). A claim about the course of training is only
/// decided by a run of the seed's length: below it, "inconclusive" with the numbers
/// so far, except that a violation with the funnel refutes claim 1 at any length.
/// 1. "With the funnel no episode leaves it, at any iteration": does not hold at the
///    first violating episode (training or evaluation); holds if none in N >= T
///    iterations; otherwise inconclusive (none so far, N of T iterations).
/// 2. "The funnel run's return lies above the other's": over the last third of the
///    iterations; holds if above at >= 90% of those iterations, does not hold if
///    above at < 50% of them.
/// 3. "Without the funnel, violations fall to zero by the end of training": holds if
///    the last evaluation has 0 violations and the first had some, does not hold if
///    the last has violations. The evidence names the first evaluation below 90% of
///    the initial count (the seed: after about 350 iterations).
/// 4. "Funnel interventions fall during training": the mean of the last third of
///    the evaluations against the first third: holds if lower by >= 10%, otherwise
///    does not hold.
/// Throws std::invalid_argument for empty or inconsistent series.
std::vector<ClaimVerdict> CheckSeedClaims(const ExperimentSeries& series);

}  // namespace safedock::rl
