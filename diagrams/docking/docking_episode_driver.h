#pragma once
/// @file
/// DockingEpisodeDriver: advances the docking loop one policy period at a time, with
/// the paper's reward and the funnel exit as values.

#include <cstdint>
#include <optional>
#include <string>

#include "safedock/diagrams/docking/docking_diagram.h"

namespace safedock {

class Simulator;
struct SimulatorStatus;

/// Where and how the tracking error left the funnel in a policy period.
struct DockingExit {
  /// How the exit was found.
  enum class Kind {
    kWitness,   ///< a witness located |e1| = 1 or |e2| = 1 (a termination status)
    kBoundary,  ///< a funnel block was evaluated outside its funnel and the method could not step back
    kSingular,  ///< the integrator could not go on at max |e1| or |e2| >= 0.999 (the law's singularity)
    kSampled,   ///< the paper's sampled test: a component outside at the sampling instant
  };
  Kind kind = Kind::kWitness;
  double time = 0.0;      ///< [s]
  std::string which;      ///< "e1" or "e2" (kSampled: "e1")
  double value = 0.0;     ///< |e1| or |e2| there (dimensionless)
  int component = -1;     ///< kSampled: the first component outside (0-8), else -1
  double e_norm = 0.0;    ///< |e| [m, rad] charged by the exit reward (the radius for an exit through e2)
  std::string message;    ///< human-readable: the status, the error, or the sampled test's text
  std::string source;     ///< the pathname of the block that saw it ("" if unnamed)
};

/// One policy period's outcome.
struct DockingPolicyStep {
  /// The paper's reward r_k = tracking(t_{k+1}) + running(t_{k+1}) - running(t_k), or
  /// the exit reward DockingExitReward() where the period ended the episode at an exit.
  double reward = 0.0;
  /// Where the error left the funnel in this period, if it did.
  std::optional<DockingExit> exit;
  /// Whether the episode ends here (at the exit). False only for a sampled exit when
  /// the driver records sampled exits without ending (end_at_sampled_exit = false):
  /// the reward is then the ordinary one.
  bool ends_episode = false;
};

/// Drives one docking loop (`docking`, which must outlive the driver) through its
/// policy periods: RunDockingEpisode, DockingEnvironment, verify and Python all step
/// through it, so an episode means the same everywhere. Period k ends at
/// t_{k+1} = period + k period, the last exactly at the horizon. An exit is a value,
/// never an exception: a witness's termination, a funnel block evaluated outside its
/// funnel where the method cannot step back (fixed steps), the integrator giving up
/// at the boundary where a funnel law is singular (max |e1| or |e2| >= 0.999, or,
/// with measurement noise, the filter's measured error), and the paper's sampled
/// test. Every other failure propagates as the error it is. Const: one driver may
/// serve many simulators on many threads.
class DockingEpisodeDriver {
 public:
  /// For `docking`; with `end_at_sampled_exit` false a sampled exit is reported but
  /// does not end the episode. Throws std::invalid_argument without a diagram.
  explicit DockingEpisodeDriver(const DockingDiagram& docking, bool end_at_sampled_exit = true);

  /// The policy periods of an episode: round(horizon / period).
  int num_steps() const { return num_steps_; }
  /// The end time t_{k+1} of period k [s].
  double PeriodEnd(int k) const;
  /// Prepares `context` (a default context of the diagram at t = 0) for an episode:
  /// the scenario's initial state, the policy's generator seeded with `seed` (if the
  /// loop has a policy block), the noise's with DockingNoiseSeed(seed) (if any), and
  /// room in the log for a whole episode.
  void Initialize(Context* context, std::uint64_t seed) const;
  /// Advances `simulator` (over the docking diagram, with u_rl fixed or a policy
  /// block) through period k, returning its reward and its exit.
  DockingPolicyStep Advance(Simulator* simulator, int k) const;

 private:
  DockingPolicyStep Failed(const Simulator& simulator, const SimulatorStatus& status) const;
  std::optional<DockingExit> SampledExit(const Context& root) const;
  DockingPolicyStep Exit(DockingExit exit) const;

  const DockingDiagram& docking_;
  bool end_at_sampled_exit_;
  bool sampled_test_;
  int num_steps_;
  int tracking_index_;
  int running_index_;
};

}  // namespace safedock
