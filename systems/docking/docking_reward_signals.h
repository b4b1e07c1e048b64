#pragma once
/// @file
/// DockingRewardSignals: the instantaneous signals of the docking reward.

#include <string>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// The instantaneous terms of the seed paper's RL reward, |.| the Euclidean norm:
///
/// - "tracking_reward" (1) = (1 - |e|) / 10, e the tracking error (output units);
/// - "intervention_rate" (1) = alpha |u_funnel - u_rl| (plant-input units): its
///   integral over a step (an Integrator) is the reward's intervention penalty;
/// - "funnel_input_norm" (1) = |alpha u_funnel|, the funnel controller's share of the
///   plant input.
///
/// With `funnel_enabled`: inputs "e" (m), "alpha" (1, the funnel controller's
/// activation weight), "u_funnel" (m) and "u_rl" (m), in that order. Without it: one
/// input "e" (m); "intervention_rate" and "funnel_input_norm" are identically 0, so
/// that wiring code is the same in both modes. Each output depends directly on the
/// inputs it reads only: tracking_reward on e, intervention_rate on alpha, u_funnel
/// and u_rl, funnel_input_norm on alpha and u_funnel (the last two on nothing without
/// the funnel). No state.
class DockingRewardSignals final : public LeafSystem {
 public:
  /// Signals for an output and a plant input of size `m` >= 1.
  DockingRewardSignals(int m, bool funnel_enabled, std::string name = "reward_signals");

  /// Size m of the error and of the inputs.
  int size() const { return m_; }
  /// Whether the funnel controller's inputs are present.
  bool funnel_enabled() const { return funnel_enabled_; }
  /// Output "tracking_reward".
  const OutputPort& get_tracking_reward_output_port() const { return get_output_port(0); }
  /// Output "intervention_rate".
  const OutputPort& get_intervention_rate_output_port() const { return get_output_port(1); }
  /// Output "funnel_input_norm".
  const OutputPort& get_funnel_input_norm_output_port() const { return get_output_port(2); }

 private:
  int m_;
  bool funnel_enabled_;
};

}  // namespace safedock
