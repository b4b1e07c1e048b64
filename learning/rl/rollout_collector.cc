#include "safedock/learning/rl/rollout_collector.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "safedock/learning/environments/vector_environment.h"
#include "safedock/learning/nn/dense.h"
#include "safedock/learning/nn/diagonal_gaussian.h"
#include "safedock/learning/rl/actor_critic.h"
#include "safedock/learning/rl/derive_seed.h"

namespace safedock::rl {

namespace {

constexpr std::uint64_t kNoiseStream = 1ULL << 63;

// The behaviour policy's choice for every column: sampled (or mean) actions and
// their log-probabilities, with the distribution recorded.
struct Decision {
  Eigen::MatrixXd input, mean, log_std, actions;
  Eigen::VectorXd logp, values;
};

void Decide(ActorCritic& model, const Eigen::MatrixXd& observations, std::vector<std::mt19937_64>& noise,
            bool explore, Decision* d) {
  model.Preprocess(observations, &d->input);
  model.Distribution(d->input, &d->mean, &d->log_std);
  model.Values(d->input, &d->values);
  d->actions.resize(d->mean.rows(), d->mean.cols());
  for (Eigen::Index j = 0; j < d->mean.cols(); ++j) {
    for (Eigen::Index i = 0; i < d->mean.rows(); ++i) {
      const double z = explore ? nn::StandardNormal(noise[static_cast<std::size_t>(j)]) : 0.0;
      d->actions(i, j) = d->mean(i, j) + std::exp(d->log_std(i, j)) * z;
    }
  }
  d->logp = nn::DiagonalGaussian::LogProb(d->mean, d->log_std, d->actions);
  if (!d->actions.allFinite() || !d->logp.allFinite() || !d->values.allFinite()) {
    throw std::runtime_error("RolloutCollector: the policy produced non-finite actions, log-probabilities or values");
  }
}

struct Slot {
  std::vector<Transition> transitions;
  std::vector<int> columns;  // sample index within the slot's buffers
  Eigen::MatrixXd input, actions, mean, log_std, raw;
  std::vector<double> logp;
  int episode = 0;  // episodes started in this iteration
  std::uint64_t episode_seed = 0;
};

void CheckModelFits(const ActorCritic& model, const VectorEnvironment& envs) {
  const int d_obs = envs.observation_size();
  const int d_act = envs.action_size();
  if (model.observation_size() != d_obs || model.action_size() != d_act) {
    throw std::invalid_argument("VectorRolloutCollector: the model maps " + std::to_string(model.observation_size()) +
                                " -> " + std::to_string(model.action_size()) + ", the environments " +
                                std::to_string(d_obs) + " -> " + std::to_string(d_act));
  }
}

// One slot per environment with buffers for `steps` samples, its first episode's
// seed in `seeds`, and one noise stream per environment in `noise`.
std::vector<Slot> MakeSlots(const VectorEnvironment& envs, int steps, std::uint64_t seed, std::uint64_t iteration,
                            int first, std::vector<std::uint64_t>* seeds, std::vector<std::mt19937_64>* noise) {
  const int n = envs.num_environments();
  const int d_obs = envs.observation_size();
  const int d_act = envs.action_size();
  std::vector<Slot> slots(static_cast<std::size_t>(n));
  seeds->assign(static_cast<std::size_t>(n), 0);
  noise->clear();
  for (int i = 0; i < n; ++i) {
    const auto global = static_cast<std::uint64_t>(first + i);
    noise->emplace_back(DeriveSeed({seed, iteration, global, kNoiseStream}));
    Slot& s = slots[static_cast<std::size_t>(i)];
    s.input.resize(d_obs, steps);
    s.raw.resize(d_obs, steps);
    s.actions.resize(d_act, steps);
    s.mean.resize(d_act, steps);
    s.log_std.resize(d_act, steps);
    s.logp.resize(static_cast<std::size_t>(steps));
    s.transitions.resize(static_cast<std::size_t>(steps));
    s.episode_seed = DeriveSeed({seed, iteration, global, 0});
    (*seeds)[static_cast<std::size_t>(i)] = s.episode_seed;
    s.episode = 1;
  }
  return slots;
}

// Stores step t's decision in every slot; the previous transition of a continuing
// episode bootstraps from this step's value.
void RecordDecision(const Decision& decision, const Eigen::MatrixXd& observations, int t, std::vector<Slot>* slots) {
  for (std::size_t i = 0; i < slots->size(); ++i) {
    Slot& s = (*slots)[i];
    const auto c = static_cast<Eigen::Index>(i);
    if (t > 0 && !s.transitions[static_cast<std::size_t>(t - 1)].terminated &&
        !s.transitions[static_cast<std::size_t>(t - 1)].truncated) {
      s.transitions[static_cast<std::size_t>(t - 1)].next_value = decision.values[c];
    }
    s.input.col(t) = decision.input.col(c);
    s.raw.col(t) = observations.col(c);
    s.actions.col(t) = decision.actions.col(c);
    s.mean.col(t) = decision.mean.col(c);
    s.log_std.col(t) = decision.log_std.col(c);
    s.logp[static_cast<std::size_t>(t)] = decision.logp[c];
    s.transitions[static_cast<std::size_t>(t)].value = decision.values[c];
  }
}

// The record of the episode of slot `s` that ended at step t: return and length
// from the slot's own transitions of this episode (summed in time order, as the
// environment does).
EpisodeRecord EndedEpisode(const Slot& s, int t, const StepResult& r, const Environment& env) {
  EpisodeRecord record;
  record.seed = s.episode_seed;
  record.terminated = r.terminated;
  record.metrics = env.GetEpisodeMetrics();
  int start = t;
  while (start > 0 && !s.transitions[static_cast<std::size_t>(start - 1)].terminated &&
         !s.transitions[static_cast<std::size_t>(start - 1)].truncated) {
    --start;
  }
  double ret = 0.0;
  for (int k = start; k <= t; ++k) ret += s.transitions[static_cast<std::size_t>(k)].reward;
  record.episode_return = ret;
  record.length = t - start + 1;
  return record;
}

// Episodes cut by the time limit at step t bootstrap from V of their final observation.
void BootstrapTruncated(ActorCritic& model, const Eigen::MatrixXd& next_observations,
                        const std::vector<int>& truncated_slots, int t, std::vector<Slot>* slots,
                        Eigen::MatrixXd* final_inputs, Eigen::VectorXd* final_values) {
  if (truncated_slots.empty()) return;
  final_inputs->resize(next_observations.rows(), static_cast<Eigen::Index>(truncated_slots.size()));
  for (std::size_t k = 0; k < truncated_slots.size(); ++k) {
    Eigen::MatrixXd one;
    model.Preprocess(next_observations.col(truncated_slots[k]), &one);
    final_inputs->col(static_cast<Eigen::Index>(k)) = one.col(0);
  }
  model.Values(*final_inputs, final_values);
  for (std::size_t k = 0; k < truncated_slots.size(); ++k) {
    (*slots)[static_cast<std::size_t>(truncated_slots[k])].transitions[static_cast<std::size_t>(t)].next_value =
        (*final_values)[static_cast<Eigen::Index>(k)];
  }
}

// Episodes still running after the last step are cut there: they bootstrap from V
// of the last observation.
void BootstrapRunning(ActorCritic& model, const Eigen::MatrixXd& observations, std::vector<Slot>* slots,
                      Eigen::MatrixXd* final_inputs, Eigen::VectorXd* final_values) {
  model.Preprocess(observations, final_inputs);
  model.Values(*final_inputs, final_values);
  for (std::size_t i = 0; i < slots->size(); ++i) {
    Transition& last = (*slots)[i].transitions.back();
    if (!last.terminated && !last.truncated) {
      last.truncated = true;
      last.next_value = (*final_values)[static_cast<Eigen::Index>(i)];
    }
  }
}

// The slots' samples concatenated environment by environment into the rollout.
void Concatenate(const std::vector<Slot>& slots, int steps, Rollout* rollout) {
  const Eigen::Index d_obs = slots.front().input.rows();
  const Eigen::Index d_act = slots.front().actions.rows();
  const Eigen::Index total = static_cast<Eigen::Index>(slots.size()) * steps;
  PpoBatch& b = rollout->batch;
  b.observations.resize(d_obs, total);
  b.actions.resize(d_act, total);
  b.old_logp.resize(total);
  b.old_mean.resize(d_act, total);
  b.old_log_std.resize(d_act, total);
  b.advantages.setZero(total);
  b.returns.setZero(total);
  rollout->raw_observations.resize(d_obs, total);
  rollout->transitions.clear();
  rollout->transitions.reserve(static_cast<std::size_t>(total));
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& s = slots[i];
    const Eigen::Index c = static_cast<Eigen::Index>(i) * steps;
    b.observations.middleCols(c, steps) = s.input;
    rollout->raw_observations.middleCols(c, steps) = s.raw;
    b.actions.middleCols(c, steps) = s.actions;
    b.old_mean.middleCols(c, steps) = s.mean;
    b.old_log_std.middleCols(c, steps) = s.log_std;
    for (int t = 0; t < steps; ++t) b.old_logp[c + t] = s.logp[static_cast<std::size_t>(t)];
    rollout->transitions.insert(rollout->transitions.end(), s.transitions.begin(), s.transitions.end());
  }
}

}  // namespace

VectorRolloutCollector::VectorRolloutCollector(VectorEnvironment& environments, int steps_per_environment,
                                               std::uint64_t seed, bool explore, int first_environment)
    : envs_(environments), steps_(steps_per_environment), seed_(seed), explore_(explore), first_(first_environment) {
  if (first_environment < 0) {
    throw std::invalid_argument("VectorRolloutCollector: first_environment must be >= 0, got " +
                                std::to_string(first_environment));
  }
  if (steps_per_environment < 1) {
    throw std::invalid_argument("VectorRolloutCollector: steps_per_environment must be >= 1, got " +
                                std::to_string(steps_per_environment));
  }
}

void VectorRolloutCollector::Collect(ActorCritic& model, std::uint64_t iteration, Rollout* rollout) {
  CheckModelFits(model, envs_);
  const int n = envs_.num_environments();
  std::vector<std::uint64_t> seeds;
  std::vector<std::mt19937_64> noise;
  std::vector<Slot> slots = MakeSlots(envs_, steps_, seed_, iteration, first_, &seeds, &noise);
  rollout->episodes.clear();
  Eigen::MatrixXd observations, next_observations, final_inputs;
  Eigen::VectorXd final_values;
  envs_.ResetAll(seeds, &observations);
  Decision decision;
  std::vector<StepResult> results;
  const std::vector<char> all(static_cast<std::size_t>(n), 1);
  std::vector<char> reset(static_cast<std::size_t>(n), 0);
  for (int t = 0; t < steps_; ++t) {
    Decide(model, observations, noise, explore_, &decision);
    RecordDecision(decision, observations, t, &slots);
    next_observations = observations;
    envs_.Step(decision.actions, all, &next_observations, &results);
    std::vector<int> truncated_slots;
    for (int i = 0; i < n; ++i) {
      Slot& s = slots[static_cast<std::size_t>(i)];
      Transition& tr = s.transitions[static_cast<std::size_t>(t)];
      const StepResult& r = results[static_cast<std::size_t>(i)];
      tr.reward = r.reward;
      tr.terminated = r.terminated;
      tr.truncated = r.truncated;
      tr.next_value = 0.0;
      reset[static_cast<std::size_t>(i)] = 0;
      if (!r.done()) continue;
      rollout->episodes.push_back(EndedEpisode(s, t, r, envs_.environment(i)));
      rollout->episodes.back().environment = first_ + i;
      rollout->episodes.back().end_step = t;
      if (r.truncated) truncated_slots.push_back(i);
      if (t + 1 < steps_) {  // the next episode of this slot
        reset[static_cast<std::size_t>(i)] = 1;
        s.episode_seed = DeriveSeed(
            {seed_, iteration, static_cast<std::uint64_t>(first_ + i), static_cast<std::uint64_t>(s.episode)});
        seeds[static_cast<std::size_t>(i)] = s.episode_seed;
        ++s.episode;
      }
    }
    BootstrapTruncated(model, next_observations, truncated_slots, t, &slots, &final_inputs, &final_values);
    envs_.ResetSome(reset, seeds, &next_observations);
    observations.swap(next_observations);
  }
  BootstrapRunning(model, observations, &slots, &final_inputs, &final_values);
  Concatenate(slots, steps_, rollout);
}

std::vector<EpisodeRecord> RunEpisodes(ActorCritic& model, VectorEnvironment& environments, int num_episodes,
                                       std::uint64_t seed, bool explore,
                                       const std::function<void(int, const Environment&)>& on_end) {
  if (num_episodes < 0) throw std::invalid_argument("RunEpisodes: num_episodes must be >= 0");
  std::vector<int> episodes(static_cast<std::size_t>(num_episodes));
  for (int e = 0; e < num_episodes; ++e) episodes[static_cast<std::size_t>(e)] = e;
  return RunEpisodes(model, environments, episodes, seed, explore, on_end);
}

std::vector<EpisodeRecord> RunEpisodes(ActorCritic& model, VectorEnvironment& environments,
                                       const std::vector<int>& episodes, std::uint64_t seed, bool explore,
                                       const std::function<void(int, const Environment&)>& on_end) {
  for (const int e : episodes) {
    if (e < 0) throw std::invalid_argument("RunEpisodes: episode numbers must be >= 0, got " + std::to_string(e));
  }
  const int num_episodes = static_cast<int>(episodes.size());
  const int n = environments.num_environments();
  std::vector<EpisodeRecord> records(static_cast<std::size_t>(num_episodes));
  Decision decision;
  std::vector<StepResult> results;
  Eigen::MatrixXd observations;
  for (int first = 0; first < num_episodes; first += n) {
    const int wave = std::min(n, num_episodes - first);
    std::vector<std::uint64_t> seeds(static_cast<std::size_t>(n), 0);
    std::vector<char> active(static_cast<std::size_t>(n), 0);
    std::vector<std::mt19937_64> noise(static_cast<std::size_t>(n));
    for (int i = 0; i < wave; ++i) {
      const auto e = static_cast<std::uint64_t>(episodes[static_cast<std::size_t>(first + i)]);
      seeds[static_cast<std::size_t>(i)] = DeriveSeed({seed, e});
      noise[static_cast<std::size_t>(i)].seed(DeriveSeed({seed, e, kNoiseStream}));
      active[static_cast<std::size_t>(i)] = 1;
      records[static_cast<std::size_t>(first + i)].seed = seeds[static_cast<std::size_t>(i)];
    }
    environments.ResetSome(active, seeds, &observations);
    int running = wave;
    while (running > 0) {
      Decide(model, observations, noise, explore, &decision);
      environments.Step(decision.actions, active, &observations, &results);
      for (int i = 0; i < wave; ++i) {
        if (!active[static_cast<std::size_t>(i)]) continue;
        EpisodeRecord& rec = records[static_cast<std::size_t>(first + i)];
        const StepResult& r = results[static_cast<std::size_t>(i)];
        rec.episode_return += r.reward;
        ++rec.length;
        if (r.done()) {
          rec.terminated = r.terminated;
          rec.metrics = environments.environment(i).GetEpisodeMetrics();
          if (on_end) on_end(episodes[static_cast<std::size_t>(first + i)], environments.environment(i));
          active[static_cast<std::size_t>(i)] = 0;
          --running;
        }
      }
    }
  }
  return records;
}

}  // namespace safedock::rl
