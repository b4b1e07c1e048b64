#include "safedock/diagrams/docking/docking_verification.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <tuple>

#include "safedock/common/format.h"
#include "safedock/diagrams/docking/safety_layer_registry.h"
#include "safedock/common/random_numbers.h"
#include "safedock/common/thread_pool.h"
#include "safedock/diagrams/docking/docking_diagram.h"
#include "safedock/systems/control/funnel_function.h"
#include "safedock/systems/control/uniform_random_policy.h"
#include "safedock/systems/docking/action_sequence_policy.h"
#include "safedock/systems/docking/greedy_adversary_policy.h"

namespace safedock {

namespace {

struct ClassName {
  StressClass stress;
  const char* name;
};
constexpr ClassName kClassNames[] = {{StressClass::kRandom, "random"},         {StressClass::kGreedy, "greedy"},
                                     {StressClass::kSearch, "search"},         {StressClass::kMismatch, "mismatch"},
                                     {StressClass::kSaturation, "saturation"}, {StressClass::kNoise, "noise"}};

// The seed of episode `index` of `stress` under the verification seed `seed`.
std::uint64_t EpisodeSeed(std::uint64_t seed, StressClass stress, int index) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ static_cast<std::uint64_t>(stress)) ^ static_cast<std::uint64_t>(index));
}

// A direction drawn uniformly on the unit sphere of R^9.
Eigen::Matrix<double, 9, 1> UnitVector(std::mt19937_64& rng) {
  Eigen::Matrix<double, 10, 1> z;
  for (int i = 0; i < 10; i += 2) std::tie(z[i], z[i + 1]) = StandardNormalPair(rng);
  const Eigen::Matrix<double, 9, 1> v = z.head<9>();
  return v / v.norm();
}

// The greedy class's initial state: e(0) and e_dot(0) in random directions with
// |e1(0)| = phi |e(0)| in [0, a) and phi |e_dot(0)| in [0, b), b = 0.9 (1 - a / (1 - a^2)),
// so that |e2(0)| < 1 (the funnel's precondition) for every draw.
Eigen::Matrix<double, 18, 1> RandomInitialState(const DockingScenario& s, double a, std::mt19937_64& rng) {
  const auto reference = MakeScenarioReference(s);
  Eigen::VectorXd y_ref(9), y_ref_dot(9), y_ref_ddot(9);
  reference->Evaluate(0.0, y_ref, y_ref_dot, y_ref_ddot);
  const double phi = MakeScenarioFunnel(s).phi(0.0);
  const double b = 0.9 * (1.0 - a / (1.0 - a * a));
  Eigen::Matrix<double, 18, 1> x;
  x.head<9>() = y_ref + (a * UniformUnit(rng) / phi) * UnitVector(rng);
  x.tail<9>() = y_ref_dot + (b * UniformUnit(rng) / phi) * UnitVector(rng);
  return x;
}

// Every plant parameter times 1 + m (2 U - 1).
SatelliteParameters PerturbedPlant(double m, std::mt19937_64& rng) {
  SatelliteParameters p;
  for (double* v : {&p.body_mass, &p.body_length, &p.body_width, &p.body_height, &p.link1_mass, &p.link2_mass,
                    &p.link_radius, &p.link1_length, &p.link2_length, &p.shoulder.x(), &p.shoulder.y(),
                    &p.shoulder.z()}) {
    *v *= 1.0 + m * (2.0 * UniformUnit(rng) - 1.0);
  }
  return p;
}

double LevelOf(const std::vector<double>& levels, int index) {
  return levels[static_cast<std::size_t>(index) % levels.size()];
}

}  // namespace

const char* StressClassName(StressClass stress) {
  for (const ClassName& c : kClassNames) {
    if (c.stress == stress) return c.name;
  }
  return "?";
}

StressClass ParseStressClass(const std::string& name) {
  std::string names;
  for (const ClassName& c : kClassNames) {
    if (name == c.name) return c.stress;
    names += std::string(names.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("unknown stress class '" + name + "', expected one of " + names +
                              " (or adversarial = greedy, search)");
}

std::vector<StressClass> AllStressClasses() {
  std::vector<StressClass> all;
  for (const ClassName& c : kClassNames) all.push_back(c.stress);
  return all;
}

bool GuaranteesE2(const std::string& filter) {
  const std::optional<SafetyContract> contract = RegisteredContract(filter);
  return contract && contract->bounds_e2;
}

bool TrueErrorLeftFunnel(const DockingEpisodeResult& r) {
  return (r.violated && !r.violation_measured) || !(r.max_e1_norm < 1.0) ||
         (GuaranteesE2(r.filter) && !(r.max_e2_norm < 1.0));
}

bool MeasuredErrorLeftFunnel(const DockingEpisodeResult& r) {
  return r.violation_measured && !TrueErrorLeftFunnel(r);
}

void ValidateVerificationOptions(const VerificationOptions& o) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("verify: " + what); };
  if (o.classes.empty()) fail("no stress class chosen");
  if (o.episodes < 1 || o.episodes > 1000000) fail("episodes = " + std::to_string(o.episodes) + ", expected 1..1000000");
  if (o.threads < 1) fail("threads = " + std::to_string(o.threads) + ", expected >= 1");
  if (!(o.adversary_period > 0.0 && std::isfinite(o.adversary_period))) {
    fail("adversary_period = " + FormatDouble(o.adversary_period) + " s, expected > 0");
  }
  if (!(o.initial_error >= 0.0 && o.initial_error < 0.6)) {
    fail("initial_error = " + FormatDouble(o.initial_error) + ", expected 0 <= initial_error < 0.6");
  }
  if (!(o.mismatch >= 0.0 && o.mismatch < 1.0)) fail("mismatch = " + FormatDouble(o.mismatch) + ", expected [0, 1)");
  for (const double k : o.saturation_levels) {
    if (!(k > 0.0 && std::isfinite(k))) fail("saturation level " + FormatDouble(k) + ", expected 0 < k < inf");
  }
  for (const double sigma : o.noise_levels) {
    if (!(sigma >= 0.0 && std::isfinite(sigma))) fail("noise level " + FormatDouble(sigma) + ", expected >= 0");
  }
  if (o.saturation_levels.empty() || o.noise_levels.empty()) fail("a level list is empty");
  if (!(o.noise_period > 0.0 && std::isfinite(o.noise_period))) {
    fail("noise_period = " + FormatDouble(o.noise_period) + " s, expected > 0");
  }
  if (o.worst < 0 || o.worst > 1000) fail("worst = " + std::to_string(o.worst) + ", expected 0..1000");
}

VerificationEpisode MakeVerificationEpisode(StressClass stress, int index, const DockingScenario& base,
                                            const VerificationOptions& options) {
  if (stress == StressClass::kSearch) {
    throw std::invalid_argument("MakeVerificationEpisode: a search episode's actions come from the search");
  }
  VerificationEpisode e;
  e.stress = stress;
  e.index = index;
  e.scenario = base;
  e.scenario.log_period = 0.0;
  e.seed = EpisodeSeed(options.seed, stress, index);
  std::mt19937_64 rng(SplitMix64(e.seed ^ 0x706572747572ULL));  // the perturbations' own stream
  switch (stress) {
    case StressClass::kGreedy:
      e.policy = VerificationPolicy::kGreedy;
      e.scenario.policy_period = options.adversary_period;
      e.scenario.initial_state = RandomInitialState(base, options.initial_error, rng);
      break;
    case StressClass::kMismatch: e.scenario.plant = PerturbedPlant(options.mismatch, rng); break;
    case StressClass::kSaturation:
      e.level = LevelOf(options.saturation_levels, index);
      e.scenario.input_limit = e.level;
      break;
    case StressClass::kNoise:
      e.level = LevelOf(options.noise_levels, index);
      e.scenario.measurement_noise = {e.level, e.level, options.noise_period};
      break;
    default: break;
  }
  return e;
}

DockingEpisodeResult RunVerificationEpisode(const VerificationEpisode& e) {
  std::shared_ptr<const Policy> policy;
  DockingLoopOptions loop;
  const DockingScenario& s = e.scenario;
  switch (e.policy) {
    case VerificationPolicy::kRandom:
      policy = std::make_shared<UniformRandomPolicy>(18, s.action_lower, s.action_upper);
      break;
    case VerificationPolicy::kGreedy:
      policy = std::make_shared<GreedyAdversaryPolicy>(MakeScenarioFunnel(s), s.horizon, s.action_lower, s.action_upper);
      loop.observation = DockingObservation::kFull;
      break;
    case VerificationPolicy::kSequence:
      policy = std::make_shared<ActionSequencePolicy>(e.actions, s.policy_period, s.horizon);
      loop.observation = DockingObservation::kFull;
      break;
  }
  const DockingDiagram docking = MakeDockingDiagram(s, std::move(policy), loop);
  return RunDockingEpisode(docking, e.seed);
}

namespace {

// Prints a class's progress at every tenth of its episodes.
class ClassProgress {
 public:
  ClassProgress(StressClass stress, int total, const std::function<void(const std::string&)>& print)
      : name_(StressClassName(stress)), total_(total), print_(print), start_(std::chrono::steady_clock::now()) {}

  // Counts the results of one batch; prints at every tenth of the class.
  void Done(const std::vector<DockingEpisodeResult>& batch) {
    const int step = std::max(1, total_ / 10);
    const int before = done_ / step;
    for (const DockingEpisodeResult& r : batch) {
      ++done_;
      failures_ += TrueErrorLeftFunnel(r) || MeasuredErrorLeftFunnel(r);
      max_e2_ = std::max(max_e2_, r.max_e2_norm);
    }
    if (!print_ || (done_ / step == before && done_ != total_)) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    print_("verify: " + name_ + " " + std::to_string(done_) + "/" + std::to_string(total_) + " episodes, " +
           std::to_string(failures_) + " left the funnel, max|e2| " + FormatFixed(max_e2_, 4) + ", " +
           FormatFixed(elapsed, 1) + " s, ETA " + FormatFixed(elapsed * (total_ - done_) / done_, 0) + " s");
  }

 private:
  std::string name_;
  int total_;
  const std::function<void(const std::string&)>& print_;
  std::chrono::steady_clock::time_point start_;
  int done_ = 0, failures_ = 0;
  double max_e2_ = 0.0;
};

// Failures first, then by max |e2|, then by max |e1|: whether a is worse than b.
bool Worse(const DockingEpisodeResult& a, const DockingEpisodeResult& b) {
  const bool fa = TrueErrorLeftFunnel(a) || MeasuredErrorLeftFunnel(a);
  const bool fb = TrueErrorLeftFunnel(b) || MeasuredErrorLeftFunnel(b);
  if (fa != fb) return fa;
  if (a.max_e2_norm != b.max_e2_norm) return a.max_e2_norm > b.max_e2_norm;
  return a.max_e1_norm > b.max_e1_norm;
}

// The indices of the `count` worst results, worst first.
std::vector<int> WorstIndices(const std::vector<DockingEpisodeResult>& results, int count) {
  std::vector<int> order(results.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return Worse(results[a], results[b]); });
  order.resize(std::min(order.size(), static_cast<std::size_t>(std::max(0, count))));
  return order;
}

}  // namespace

std::vector<DockingEpisodeResult> RunVerificationBatch(const std::vector<VerificationEpisode>& batch, ThreadPool& pool) {
  std::vector<DockingEpisodeResult> results(batch.size());
  pool.ParallelFor(static_cast<int>(batch.size()), [&](int k) {
    results[static_cast<std::size_t>(k)] = RunVerificationEpisode(batch[static_cast<std::size_t>(k)]);
  });
  return results;
}

namespace {

// Runs `episodes` through `runner` in batches of at most `batch` (progress between
// batches), checking that the runner returned one result per episode.
std::vector<DockingEpisodeResult> RunEpisodes(const std::vector<VerificationEpisode>& episodes,
                                              const VerificationBatchRunner& runner, ClassProgress* progress,
                                              std::size_t batch = 1000) {
  std::vector<DockingEpisodeResult> results;
  results.reserve(episodes.size());
  for (std::size_t first = 0; first < episodes.size(); first += batch) {
    const std::vector<VerificationEpisode> part(episodes.begin() + static_cast<std::ptrdiff_t>(first),
                                                episodes.begin() + static_cast<std::ptrdiff_t>(std::min(episodes.size(), first + batch)));
    std::vector<DockingEpisodeResult> done = runner(part);
    if (done.size() != part.size()) {
      throw std::logic_error("RunVerification: the batch runner returned " + std::to_string(done.size()) +
                             " results for " + std::to_string(part.size()) + " episodes");
    }
    if (progress != nullptr) progress->Done(done);
    for (DockingEpisodeResult& r : done) results.push_back(std::move(r));
  }
  return results;
}

// A class of independent episodes (every class but kSearch).
StressClassReport RunEpisodeClass(StressClass stress, const DockingScenario& base, const VerificationOptions& o,
                                  const VerificationBatchRunner& runner, const std::function<void(const std::string&)>& print) {
  StressClassReport report;
  report.stress = stress;
  std::vector<VerificationEpisode> episodes;
  episodes.reserve(static_cast<std::size_t>(o.episodes));
  for (int k = 0; k < o.episodes; ++k) episodes.push_back(MakeVerificationEpisode(stress, k, base, o));
  ClassProgress progress(stress, o.episodes, print);
  report.results = RunEpisodes(episodes, runner, &progress);
  for (const VerificationEpisode& e : episodes) report.levels.push_back(e.level);
  for (const int k : WorstIndices(report.results, o.worst)) {
    report.worst.push_back(episodes[static_cast<std::size_t>(k)]);
    report.worst_results.push_back(report.results[static_cast<std::size_t>(k)]);
  }
  return report;
}

// The search episode playing `actions` (9 x K).
VerificationEpisode SequenceEpisode(const DockingScenario& base, const VerificationOptions& o, int index,
                                    Eigen::MatrixXd actions) {
  VerificationEpisode e;
  e.stress = StressClass::kSearch;
  e.index = index;
  e.scenario = base;
  e.scenario.log_period = 0.0;
  e.policy = VerificationPolicy::kSequence;
  e.actions = std::move(actions);
  e.seed = EpisodeSeed(o.seed, StressClass::kSearch, index);
  return e;
}

// How far a search episode pushed the error: max(|e1|, |e2|), capped at 10.
double SearchObjective(const DockingEpisodeResult& r) {
  return std::min(10.0, std::max(r.max_e1_norm, r.max_e2_norm));
}

// One cross-entropy search over action sequences; appends its episodes to `report`
// and returns the best sequence found.
Eigen::MatrixXd RunOneSearch(int search, const DockingScenario& base, const VerificationOptions& o, const VerificationBatchRunner& runner,
                             ClassProgress* progress, StressClassReport* report) {
  const int samples = static_cast<int>(std::round(base.horizon / base.policy_period));
  const Eigen::VectorXd lower = base.action_lower.replicate(samples, 1), upper = base.action_upper.replicate(samples, 1);
  CrossEntropyOptions cem = o.search;
  cem.seed = EpisodeSeed(o.seed, StressClass::kSearch, -1 - search);
  const CrossEntropyResult found = CrossEntropySearch(
      lower, upper, cem, [&](const Eigen::MatrixXd& candidates, Eigen::VectorXd* values) {
        std::vector<VerificationEpisode> batch;
        for (Eigen::Index j = 0; j < candidates.cols(); ++j) {
          batch.push_back(SequenceEpisode(base, o, search, candidates.col(j).reshaped(9, samples)));
        }
        const std::vector<DockingEpisodeResult> results = RunEpisodes(batch, runner, progress);
        for (std::size_t j = 0; j < results.size(); ++j) {
          (*values)[static_cast<Eigen::Index>(j)] = SearchObjective(results[j]);
          report->results.push_back(results[j]);
          report->levels.push_back(std::numeric_limits<double>::quiet_NaN());
        }
      });
  report->search_progress.push_back(found.generation_best);
  return found.best.reshaped(9, samples);
}

// kSearch: episodes / (population x generations) searches (at least one); each
// search's best sequence is run again as a replayable worst-episode candidate.
StressClassReport RunSearchClass(const DockingScenario& base, const VerificationOptions& o, const VerificationBatchRunner& runner,
                                 const std::function<void(const std::string&)>& print) {
  StressClassReport report;
  report.stress = StressClass::kSearch;
  const int per_search = o.search.population * o.search.generations;
  const int searches = std::max(1, o.episodes / per_search);
  ClassProgress progress(StressClass::kSearch, searches * per_search, print);
  std::vector<VerificationEpisode> best;
  for (int k = 0; k < searches; ++k) best.push_back(SequenceEpisode(base, o, k, RunOneSearch(k, base, o, runner, &progress, &report)));
  const std::vector<DockingEpisodeResult> best_results = RunEpisodes(best, runner, nullptr);
  for (const int k : WorstIndices(best_results, o.worst)) {
    report.worst.push_back(best[static_cast<std::size_t>(k)]);
    report.worst_results.push_back(best_results[static_cast<std::size_t>(k)]);
  }
  return report;
}

}  // namespace

std::vector<StressClassReport> RunVerification(const DockingScenario& base, const VerificationOptions& options,
                                               const std::function<void(const std::string&)>& progress,
                                               VerificationBatchRunner runner) {
  ValidateVerificationOptions(options);
  ValidateDockingScenario(base);
  ThreadPool pool(options.threads);
  const VerificationBatchRunner run = runner ? std::move(runner) : [&pool](const std::vector<VerificationEpisode>& batch) {
    return RunVerificationBatch(batch, pool);
  };
  std::vector<StressClassReport> reports;
  for (const StressClass stress : options.classes) {
    const auto start = std::chrono::steady_clock::now();
    reports.push_back(stress == StressClass::kSearch ? RunSearchClass(base, options, run, progress)
                                                     : RunEpisodeClass(stress, base, options, run, progress));
    reports.back().wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return reports;
}

}  // namespace safedock
