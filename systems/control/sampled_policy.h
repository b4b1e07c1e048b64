#pragma once
/// @file
/// SampledPolicy: a Policy run as a sampled-data block (the learning component).

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "safedock/systems/control/policy.h"
#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// Runs a Policy every `period` seconds and holds its action in between.
///
/// At t_k = offset + k * period (a periodic unrestricted update) the block reads
/// input "observation" (the policy's observation size), calls policy.Act() with the
/// context's random generator, clips the action element-wise to [lower, upper] and
/// stores it as its discrete state; output "action" (the policy's action size) is
/// that state, so a_k holds on [t_k, t_{k+1}) (zero before the first sample). The
/// output depends on no input directly, so the block breaks algebraic loops.
///
/// State: discrete state = the held action; abstract state 0 = the std::mt19937_64
/// generator, seeded with the constructor's seed in a default context (SetSeed()
/// reseeds one context). Cloning a context copies the generator's state. No heap
/// allocation per event (the observation is copied into preallocated scratch).
class SampledPolicy final : public LeafSystem {
 public:
  /// Runs `policy` (not null; shared, never modified) every `period` > 0 seconds
  /// from `offset` >= 0 seconds, clipping actions to [lower, upper] (the policy's
  /// action size, lower <= upper element-wise, not NaN; units of the action).
  /// Throws std::invalid_argument otherwise.
  SampledPolicy(std::shared_ptr<const Policy> policy, double period, const Eigen::VectorXd& lower,
                const Eigen::VectorXd& upper, std::uint64_t seed = 0, double offset = 0.0,
                std::string name = "sampled_policy");

  /// The seed paper's action bounds (lower, upper): [-0.75, 0.75]^6 x [-0.15, 0.15]^3
  /// (units of the plant input the action drives: six body and three joint inputs).
  static std::pair<Eigen::VectorXd, Eigen::VectorXd> SeedActionBounds();

  /// Reseeds the generator in `context` (this block's context; in a diagram use
  /// Diagram::GetMutableSubsystemContext()). The held action is not changed.
  void SetSeed(Context* context, std::uint64_t seed) const;
  /// The generator in `context` (this block's context).
  const std::mt19937_64& get_generator(const Context& context) const;

  /// The policy.
  const Policy& policy() const { return *policy_; }
  /// Sampling period, seconds.
  double period() const { return period_; }
  /// Time of the first sample, seconds.
  double offset() const { return offset_; }
  /// The seed of a default context's generator.
  std::uint64_t default_seed() const { return seed_; }
  /// Lower clipping bound of the action.
  const Eigen::VectorXd& lower() const { return lower_; }
  /// Upper clipping bound of the action.
  const Eigen::VectorXd& upper() const { return upper_; }
  /// Input "observation".
  const InputPort& get_observation_input_port() const { return get_input_port(0); }
  /// Output "action".
  const OutputPort& get_action_output_port() const { return get_output_port(0); }

 private:
  void Sample(Context* context) const;

  std::shared_ptr<const Policy> policy_;
  double period_;
  double offset_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  std::uint64_t seed_;
  const InputPort* observation_ = nullptr;
  int rng_ = -1;          // abstract state: std::mt19937_64
  int observation_copy_ = -1;  // scratch: Eigen::VectorXd of the observation size
};

}  // namespace safedock
