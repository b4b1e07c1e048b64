#pragma once
/// @file
/// DwellTimeActivation: switches the funnel controller on only in the
/// safety-critical region, and keeps it on for a dwell time.

#include <string>
#include <vector>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

/// alpha(t) = max(0, max over s in [t - t_d, t] of |e2(s)| - lambda), the seed's
/// activation: input "e2_norm" (1), output "alpha" (1).
///
/// Continuous-time implementation (docs/control.md): the window maximum is
///   M(t) = max(|e2(t)|, max of |e2| at the accepted steps in [t - t_d, t],
///              |e2(t - t_d)| interpolated linearly between the steps around it),
/// the past being recorded after every accepted step (a per-step publish into the
/// context's scratch storage) and the present read from the input. M is continuous
/// in t; its error is that of sampling |e2| at the steps, at most h^2 max|d2|e2|/dt2| / 8
/// for step h (bound h with SimulatorConfig::max_step). Two witness functions on
/// M - lambda locate, to the integrator's root tolerance, each onset (alpha leaves
/// 0) and release (alpha returns to 0); they are the interventions. Since M >= |e2|
/// stays above lambda for t_d after |e2| rises through lambda, onsets are at least
/// t_d apart: the activation cannot chatter.
class DwellTimeActivation final : public LeafSystem {
 public:
  /// The record of interventions in one context (times in seconds).
  struct Interventions {
    std::vector<double> onsets;    ///< times alpha left 0 (the first may be the start time)
    std::vector<double> releases;  ///< times alpha returned to 0
    /// Time with alpha > 0 in [start, t] (seconds), for t after the last event.
    double ActiveTime(double t) const;
  };

  /// Threshold `lambda` in (0, 1) and dwell time `dwell_time` > 0 (seconds). At most
  /// `history_capacity` past steps are kept within one dwell time; beyond that the
  /// oldest are dropped (accuracy then degrades at the window's left end).
  DwellTimeActivation(double lambda, double dwell_time, int history_capacity = 4096,
                      std::string name = "activation");

  /// The threshold lambda.
  double lambda() const { return lambda_; }
  /// The dwell time t_d, seconds.
  double dwell_time() const { return dwell_time_; }
  /// M(t): the window maximum of |e2| in `context` (this block's context).
  double WindowMaximum(const Context& context) const;
  /// The interventions in `context` so far (an episode that starts with alpha > 0
  /// counts an onset at its start time).
  Interventions GetInterventions(const Context& context) const;

  /// Input "e2_norm".
  const InputPort& get_e2_norm_input_port() const { return get_input_port(0); }
  /// Output "alpha".
  const OutputPort& get_alpha_output_port() const { return get_output_port(0); }

 private:
  // Past samples (t, |e2|) at accepted steps, in a ring buffer, and a monotone
  // queue of the candidates for the window maximum (decreasing values).
  struct History {
    explicit History(int capacity);
    void Clear();
    void Record(double t, double value, double dwell_time);
    int size() const { return count; }
    double time(int i) const { return t[(head + i) % capacity]; }
    double value(int i) const { return m[(head + i) % capacity]; }
    int capacity;
    std::vector<double> t, m;
    int head = 0, count = 0;
    std::vector<double> q_t, q_m;
    int q_head = 0, q_count = 0;
    bool started = false;
    bool active_at_start = false;
    double start_time = 0.0;
  };

  double Maximum(const History& h, double t, double now_value) const;

  double lambda_;
  double dwell_time_;
  int history_;
  int interventions_;
  int window_maximum_;  // cache entry: M at the context's state
};

}  // namespace safedock
