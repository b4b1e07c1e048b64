#pragma once
/// @file
/// RunVerification: the guarded docking loop under classes of stress (`safedock verify`).

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/common/cross_entropy_search.h"
#include "safedock/diagrams/docking/docking_episode.h"
#include "safedock/diagrams/docking/docking_scenario.h"

namespace safedock {

class ThreadPool;

/// The classes of stress of docs/verification.md.
enum class StressClass {
  kRandom,      ///< uniformly random actions (the seed's evaluation)
  kGreedy,      ///< GreedyAdversaryPolicy from random initial errors inside the funnel
  kSearch,      ///< cross-entropy search over action sequences maximising max |e2|
  kMismatch,    ///< random actions; every plant parameter drawn in +-mismatch of the seed's
  kSaturation,  ///< random actions; the plant input clipped at k times the RL bound, k swept
  kNoise,       ///< random actions; Gaussian noise on the measured y, y_dot, sigma swept
};

/// "random", "greedy", "search", "mismatch", "saturation" or "noise".
const char* StressClassName(StressClass stress);
/// The class named `name` (as StressClassName); throws std::invalid_argument listing them.
StressClass ParseStressClass(const std::string& name);
/// Every class, in the order above.
std::vector<StressClass> AllStressClasses();

/// The learner of a verification episode.
enum class VerificationPolicy {
  kRandom,    ///< UniformRandomPolicy in the scenario's action box
  kGreedy,    ///< GreedyAdversaryPolicy (the nominal model)
  kSequence,  ///< ActionSequencePolicy playing `actions`
};

/// One verification episode, complete enough to replay bit for bit.
struct VerificationEpisode {
  StressClass stress = StressClass::kRandom;
  int index = 0;              ///< in its class
  DockingScenario scenario;   ///< perturbations included; log_period 0 as verify runs it
  VerificationPolicy policy = VerificationPolicy::kRandom;
  Eigen::MatrixXd actions;    ///< kSequence: 9 x K, one column per policy period
  std::uint64_t seed = 0;     ///< the policy's (and the noise's, DockingNoiseSeed) seed
  double level = std::numeric_limits<double>::quiet_NaN();  ///< kSaturation: k; kNoise: sigma; else NaN
};

/// Builds the episode's docking loop (MakeDockingDiagram) and runs it (RunDockingEpisode).
DockingEpisodeResult RunVerificationEpisode(const VerificationEpisode& episode);

/// Whether the filter named `filter` (DockingDiagram::filter_name()) guarantees |e2| < 1
/// too, as its registered contract says (the funnel controller's filters, whose law is
/// defined only there). Every filter is judged on the prescribed funnel |e1| < 1.
bool GuaranteesE2(const std::string& filter);
/// Whether the true error left the funnel in `r`: an exit stopped the run (not one the
/// filter measured through noise), or a recorded |e1| reached 1, or for a filter that
/// GuaranteesE2, a recorded |e2| did.
bool TrueErrorLeftFunnel(const DockingEpisodeResult& r);
/// Whether the run stopped because the filter's measured (noisy) error left the funnel,
/// where the funnel law is undefined, while the true error had not.
bool MeasuredErrorLeftFunnel(const DockingEpisodeResult& r);

/// Settings of a verification.
struct VerificationOptions {
  std::vector<StressClass> classes = AllStressClasses();
  int episodes = 10000;           ///< per class, >= 1
  int threads = 1;                ///< >= 1; results do not depend on it
  std::uint64_t seed = 0;         ///< every episode's seed derives from it
  double adversary_period = 0.1;  ///< kGreedy: its sampling period [s] (10x the seed's learner)
  double initial_error = 0.5;     ///< kGreedy: |e1(0)| drawn in [0, this), in [0, 0.6)
  double mismatch = 0.2;          ///< kMismatch: relative spread of each plant parameter, in [0, 1)
  std::vector<double> saturation_levels = {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};  ///< k > 0
  std::vector<double> noise_levels = {1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1};  ///< sigma on y [m, rad] and y_dot [per s]
  double noise_period = 0.05;     ///< kNoise: sensor period [s]
  CrossEntropyOptions search;     ///< kSearch: one search's settings; episodes / (population x generations) searches
  int worst = 3;                  ///< worst episodes kept per class, >= 0
};

/// Throws std::invalid_argument naming the option for an out-of-range one.
void ValidateVerificationOptions(const VerificationOptions& options);

/// The episode `index` of a class other than kSearch, from `base` (a scenario) and `options`.
VerificationEpisode MakeVerificationEpisode(StressClass stress, int index, const DockingScenario& base,
                                            const VerificationOptions& options);

/// What one class did.
struct StressClassReport {
  StressClass stress = StressClass::kRandom;
  std::vector<DockingEpisodeResult> results;  ///< every episode, in order (no logs)
  std::vector<double> levels;                 ///< each episode's level (NaN where the class has none)
  std::vector<VerificationEpisode> worst;     ///< the worst episodes, worst first (replayable)
  std::vector<DockingEpisodeResult> worst_results;  ///< their results
  std::vector<std::vector<double>> search_progress;  ///< kSearch: each search's best max |e2| per generation
  double wall_time_s = 0.0;
};

/// A class's numbers.
struct StressClassSummary {
  int episodes = 0;
  int violations = 0;         ///< TrueErrorLeftFunnel
  int measured_exits = 0;     ///< MeasuredErrorLeftFunnel
  /// Quantiles of the episodes' max |e1| and max |e2|: min, 50 %, 90 %, 99 %, max.
  std::vector<double> e1_quantiles, e2_quantiles;
  double min_margin = 0.0;       ///< 1 - the largest max |e2| (the guarantee's margin if the filter GuaranteesE2)
  double min_margin_e1 = 0.0;    ///< 1 - the largest max |e1| (the guarantee's margin otherwise)
  double peak_correction = 0.0;  ///< the largest |u - u_rl| [input units]
  double mean_interventions = 0.0;
  int episodes_with_interventions = 0;
  /// kSaturation and kNoise: per level (ascending), episodes, violations, measured exits and the largest max |e2|.
  struct Level {
    double level = 0.0;
    int episodes = 0, violations = 0, measured_exits = 0;
    double max_e2 = 0.0;
  };
  std::vector<Level> levels;
  /// "holds (margin m)", "broken: n of N episodes left the funnel", or for a swept class
  /// where it breaks: "broken at k = 3 (...); holds for k >= 4", "broken at every level (...)".
  std::string verdict;
};

/// The numbers of `report` (quantiles by nearest rank).
StressClassSummary SummarizeStressClass(const StressClassReport& report);

/// Runs a batch of episodes and returns their results in the batch's order. The
/// default runs them on a thread pool of options.threads. A distributed runner (e.g.
/// over MPI ranks) runs its share in each process and gathers the others': every
/// process must then return the same results, so that all of them agree on the
/// search's next generation and on the report.
using VerificationBatchRunner =
    std::function<std::vector<DockingEpisodeResult>(const std::vector<VerificationEpisode>& batch)>;

/// Runs `batch` on `pool`'s threads, results in order (the default runner's work; a
/// distributed runner calls it on its share).
std::vector<DockingEpisodeResult> RunVerificationBatch(const std::vector<VerificationEpisode>& batch, ThreadPool& pool);

/// Runs every class of `options` on `base` (its filter guards the loop; log_period is
/// set to 0), printing progress through `progress` (a line at a time, may be empty),
/// each batch of episodes through `runner` (default: the thread pool). The results do
/// not depend on options.threads or on how a runner splits a batch.
std::vector<StressClassReport> RunVerification(const DockingScenario& base, const VerificationOptions& options,
                                               const std::function<void(const std::string&)>& progress,
                                               VerificationBatchRunner runner = {});

/// The episode as YAML (stress, index, policy, seed, level; the scenario and the actions
/// are written beside it by the caller) and back.
std::string VerificationEpisodeToYaml(const VerificationEpisode& episode, const DockingEpisodeResult& expected);
/// Reads a replay folder written by WriteVerificationEpisode: DIR/episode.yaml,
/// DIR/scenario.yaml and (kSequence) DIR/actions.csv. Throws std::invalid_argument
/// naming the file and line for anything malformed. `expected` gets the recorded outcome.
VerificationEpisode LoadVerificationEpisode(const std::string& dir, DockingEpisodeResult* expected);
/// Writes the replay folder DIR (created) for `episode` and its `result`.
void WriteVerificationEpisode(const std::string& dir, const VerificationEpisode& episode,
                              const DockingEpisodeResult& result);
/// The differences between a replay folder's recorded outcome `x` and its replay `r`
/// (violated, end_time, the largest errors, return, peak correction, steps), one
/// "\n  name: recorded A, replayed B" each; "" if they agree bit for bit.
std::string ReplayDifferences(const DockingEpisodeResult& x, const DockingEpisodeResult& r);

}  // namespace safedock
