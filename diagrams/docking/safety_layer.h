#pragma once
/// @file
/// SafetyLayer: the seam every safety filter of the docking loop implements.

#include <functional>
#include <string>

#include "safedock/systems/control/dwell_time_activation.h"

namespace safedock {

class Context;
class Diagram;
class DiagramBuilder;
class InputPort;
class OutputPort;
struct DockingScenario;

/// The signals a safety layer may read in the docking loop (all of size 9 but state,
/// 18; units and frames the plant's, docs/model.md). y, y_dot and state are what the
/// filter measures: the plant's, or with measurement noise the noisy ones (the funnel
/// is judged on the plant's own, by the loop).
struct SafetyLayerSignals {
  const DockingScenario& scenario;  ///< the loop's scenario (funnel, activation, settings)
  const OutputPort& state;          ///< x = (q, qdot) as measured (18)
  const OutputPort& y;              ///< the measured output y (m, rad)
  const OutputPort& y_dot;          ///< its rate (m/s, rad/s)
  const OutputPort& y_ref;          ///< the reference y_ref(t)
  const OutputPort& y_ref_dot;      ///< dy_ref/dt
  const OutputPort& y_ref_ddot;     ///< d^2y_ref/dt^2
  /// Connects the learner's proposed input u_rl (9, plant-input units) to an input
  /// port of the layer's (call it once per port that reads u_rl).
  std::function<void(const InputPort&)> connect_u_rl;
};

/// What the loop reads back from a safety layer once it has added its blocks.
struct SafetyLayerPorts {
  const OutputPort* u = nullptr;                  ///< the applied input (9), to the actuators
  const OutputPort* correction = nullptr;         ///< u - u_rl (9): what the layer changed
  const OutputPort* activity = nullptr;           ///< (1) > 0 while the layer acts (the log's alpha)
  /// (1) the running cost's rate [input units]: its integral over a policy period is
  /// the reward's intervention penalty (the paper's alpha |u_funnel - u_rl| for the
  /// funnel layers).
  const OutputPort* intervention_rate = nullptr;
  /// (1) the size of the layer's share of u [input units]; its running maximum is
  /// the episode's peak correction.
  const OutputPort* correction_norm = nullptr;
  /// (1 each) the transformed errors |e1| = phi |e| and |e2| as the layer measures
  /// them, for a layer that runs a funnel controller. Null for a layer that does not:
  /// the loop then measures them with a FunnelMonitor (which also detects the exit).
  const OutputPort* e1_norm = nullptr;
  const OutputPort* e2_norm = nullptr;
};

/// What a safety layer promises, written down so that reports and `safedock verify`
/// can judge it: which transformed errors it keeps below 1, under which assumptions,
/// and what one of its interventions is.
struct SafetyContract {
  /// Whether the layer guards u_rl at all (false for "none": u = u_rl).
  bool guarded = true;
  /// It keeps |e1| = phi |e| below 1 (the error inside the funnel) under `assumptions`.
  bool bounds_e1 = false;
  /// It keeps |e2| below 1 as well (the funnel controller's second transformed error).
  bool bounds_e2 = false;
  /// Whether the guarantee needs no model of the plant (the funnel controller's
  /// high-gain property holds for any parameters): it then covers a model mismatch.
  bool model_free = false;
  /// Whether it runs a funnel controller whose law is singular at |e1| = 1 or
  /// |e2| = 1 (an integrator driven there cannot go on: the driver counts that as
  /// leaving the funnel, DockingEpisodeDriver).
  bool singular_at_boundary = false;
  /// Under what the guarantee holds, e.g. "the nominal model, exact measurements,
  /// unsaturated inputs".
  std::string assumptions;
  /// What counts as one intervention, e.g. "an onset of alpha > 0".
  std::string intervention;
};

/// One safety layer of one docking loop: it adds its blocks between the learner's
/// proposed input u_rl and the plant, and afterwards reads its records (the
/// interventions) from a context of the diagram it was built into. A layer object is
/// made by its registered factory (SafetyLayerRegistry) for one loop, added once,
/// then immutable: GetInterventions() is const and may run on many threads.
///
/// To add a filter: implement this (or, for a memoryless filter, a SafetyFilter,
/// which SafetyFilterLayer wraps), and register a factory under its name
/// (docs/control.md, "Writing a safety filter").
class SafetyLayer {
 public:
  virtual ~SafetyLayer() = default;
  SafetyLayer(const SafetyLayer&) = delete;
  SafetyLayer& operator=(const SafetyLayer&) = delete;

  /// The registered name, e.g. the paper's "dwell_time_funnel" (reports, errors).
  const std::string& name() const { return name_; }
  /// What the layer promises.
  virtual SafetyContract contract() const = 0;
  /// Adds the layer's blocks to `builder`, reading `signals`; returns its ports
  /// (u, correction, activity, intervention_rate and correction_norm are required).
  /// Called once per layer object; throws std::logic_error on a second call.
  SafetyLayerPorts AddTo(DiagramBuilder& builder, const SafetyLayerSignals& signals);
  /// The interventions so far in `root` (a context of `diagram`, the loop the layer
  /// was added to), as the contract defines them.
  virtual DwellTimeActivation::Interventions GetInterventions(const Diagram& diagram, const Context& root) const = 0;

 protected:
  /// A layer registered as `name`.
  explicit SafetyLayer(std::string name) : name_(std::move(name)) {}
  /// Adds the blocks (AddTo() checks the ports it returns).
  virtual SafetyLayerPorts DoAddTo(DiagramBuilder& builder, const SafetyLayerSignals& signals) = 0;

 private:
  std::string name_;
  bool added_ = false;
};

}  // namespace safedock
