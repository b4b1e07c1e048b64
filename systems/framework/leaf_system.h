#pragma once
/// @file
/// LeafSystem: the base class of every block. Declare ports, state, parameters and
/// events in the constructor; compute in the callbacks.

#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "safedock/systems/framework/event.h"
#include "safedock/systems/framework/system.h"

namespace safedock {

/// Computes a vector value (an output port or a cache entry) from a Context.
using VectorCalc = std::function<void(const Context&, Eigen::Ref<Eigen::VectorXd>)>;

/// Which inputs an output port depends on directly (without passing through state).
/// Inferred by default: the calculator is run once on a probe context and every input
/// it reads counts. Declare it when the calculator reads inputs conditionally.
class OutputDependencies {
 public:
  /// Inferred from the inputs the calculator reads (the default).
  static OutputDependencies Inferred() { return OutputDependencies(Kind::kInferred, {}); }
  /// Depends on no input (state, time and parameters only).
  static OutputDependencies None() { return OutputDependencies(Kind::kListed, {}); }
  /// Depends on every input.
  static OutputDependencies AllInputs() { return OutputDependencies(Kind::kAll, {}); }
  /// Depends on the listed input ports (by index).
  static OutputDependencies Inputs(std::vector<int> ports) {
    return OutputDependencies(Kind::kListed, std::move(ports));
  }

  enum class Kind { kInferred, kAll, kListed };
  Kind kind() const { return kind_; }
  const std::vector<int>& ports() const { return ports_; }

 private:
  OutputDependencies(Kind kind, std::vector<int> ports) : kind_(kind), ports_(std::move(ports)) {}
  Kind kind_;
  std::vector<int> ports_;
};

/// A block: a System with its own ports, state and events (not a Diagram).
/// A subclass declares everything in its constructor and overrides
/// DoCalcTimeDerivatives() if it has continuous state. See docs/writing-a-block.md.
class LeafSystem : public System {
 public:
  ~LeafSystem() override;

  std::vector<bool> DirectFeedthroughInputs(int output) const override;
  void AppendLeafSystems(std::vector<const LeafSystem*>* leaves) const override;

  /// Evaluates cache entry `index` (declared with DeclareCacheEntry) in `context`.
  const Eigen::VectorXd& EvalCacheEntry(const Context& context, int index) const;

  /// The declared periodic discrete updates.
  const std::vector<PeriodicDiscreteUpdateEvent>& periodic_discrete_updates() const {
    return discrete_updates_;
  }
  /// The declared periodic unrestricted updates.
  const std::vector<PeriodicUnrestrictedUpdateEvent>& periodic_unrestricted_updates() const {
    return unrestricted_updates_;
  }
  /// The declared publish events.
  const std::vector<PublishEvent>& publish_events() const { return publish_events_; }
  /// The declared witness functions.
  const std::vector<WitnessFunction>& witness_functions() const { return witnesses_; }

 protected:
  /// A leaf called `name` (a Diagram builder names unnamed systems).
  explicit LeafSystem(std::string name = "");

  /// Declares a vector input port of `size` elements.
  const InputPort& DeclareVectorInputPort(std::string name, int size);
  /// Declares a vector output port of `size` elements computed by `calc`.
  const OutputPort& DeclareVectorOutputPort(
      std::string name, int size, VectorCalc calc,
      OutputDependencies dependencies = OutputDependencies::Inferred());
  /// As above with a member function `void S::Calc(const Context&, Eigen::Ref<VectorXd>) const`.
  template <class S>
  const OutputPort& DeclareVectorOutputPort(
      std::string name, int size, void (S::*calc)(const Context&, Eigen::Ref<Eigen::VectorXd>) const,
      OutputDependencies dependencies = OutputDependencies::Inferred()) {
    const S* self = static_cast<const S*>(this);
    return DeclareVectorOutputPort(
        std::move(name), size,
        [self, calc](const Context& c, Eigen::Ref<Eigen::VectorXd> y) { (self->*calc)(c, y); },
        std::move(dependencies));
  }
  /// Declares a cached intermediate value (e.g. a mass matrix shared by several
  /// outputs and the derivatives); returns its index for EvalCacheEntry().
  int DeclareCacheEntry(std::string name, int size, VectorCalc calc);

  /// Declares `size` continuous state variables, initially zero.
  void DeclareContinuousState(int size);
  /// Declares continuous state variables with initial value `initial`.
  void DeclareContinuousState(const Eigen::VectorXd& initial);
  /// Declares `size` discrete state variables, initially zero.
  void DeclareDiscreteState(int size);
  /// Declares discrete state variables with initial value `initial`.
  void DeclareDiscreteState(const Eigen::VectorXd& initial);
  /// Declares a numeric parameter vector; returns its index for
  /// Context::get_numeric_parameter().
  int DeclareNumericParameter(std::string name, const Eigen::VectorXd& default_value);
  /// Declares an abstract (non-numeric) state value; returns its index.
  template <class T>
  int DeclareAbstractState(T initial) {
    abstract_defaults_.push_back(std::make_unique<Value<T>>(std::move(initial)));
    return static_cast<int>(abstract_defaults_.size()) - 1;
  }
  /// Declares per-context scratch storage (not state); returns its index for
  /// Context::get_scratch().
  template <class T>
  int DeclareScratch(T initial) {
    scratch_defaults_.push_back(std::make_unique<Value<T>>(std::move(initial)));
    return static_cast<int>(scratch_defaults_.size()) - 1;
  }

  /// Declares xd <- handler(context) at t = offset + k * period.
  void DeclarePeriodicDiscreteUpdateEvent(double period, double offset, DiscreteUpdateHandler handler);
  /// Declares an update of any state at t = offset + k * period.
  void DeclarePeriodicUnrestrictedUpdateEvent(double period, double offset,
                                              UnrestrictedUpdateHandler handler);
  /// Declares a publish event at t = offset + k * period.
  void DeclarePeriodicPublishEvent(double period, double offset, PublishHandler handler);
  /// Declares a publish event at initialisation and after every accepted step.
  void DeclarePerStepPublishEvent(PublishHandler handler);
  /// Declares a witness function called `name`: when `guard` changes sign in
  /// `direction`, the simulator stops at that time and calls `handler` (may be
  /// null). A handler returning EventStatus::ReachedTermination() ends the
  /// simulation there: Simulator::AdvanceTo() returns a termination status.
  void DeclareWitnessFunction(std::string name, WitnessDirection direction, WitnessGuard guard,
                              WitnessHandler handler);
  /// As above with a handler `void(Context*)` that never ends the simulation (it
  /// reports EventStatus::Succeeded()).
  template <class F>
    requires std::is_void_v<std::invoke_result_t<F&, Context*>>
  void DeclareWitnessFunction(std::string name, WitnessDirection direction, WitnessGuard guard, F handler) {
    DeclareWitnessFunction(std::move(name), direction, std::move(guard),
                           WitnessHandler([h = std::move(handler)](Context* c) mutable {
                             h(c);
                             return EventStatus::Succeeded();
                           }));
  }

  /// Override to give d/dt of the continuous state. The default throws if the system
  /// declared continuous state.
  void DoCalcTimeDerivatives(const Context& context,
                             Eigen::Ref<Eigen::VectorXd> derivatives) const override;

 private:
  struct CacheDeclaration {
    std::string name;
    int size;
    VectorCalc calc;
  };

  std::unique_ptr<Context> DoAllocateContext(ContextSizes* sizes) const override;
  void DoSetDefaultContext(Context* context) const override;
  const Eigen::VectorXd& DoEvalVectorOutput(const Context& context, int index) const override;
  void DoAppendGraphviz(const std::string& id, std::string* out) const override;
  // Cache slot `slot` of this leaf in `context`: the cached value if current, else
  // computed (ComputeCacheSlot). Inline: it runs on every port read.
  const Eigen::VectorXd& EvalCacheSlot(const Context& context, int slot) const {
    internal::CacheEntry& entry = storage(context).cache[context.cache_start_ + slot];
    if (entry.epoch == storage(context).epoch) return entry.value;
    return ComputeCacheSlot(context, slot, &entry);
  }
  const Eigen::VectorXd& ComputeCacheSlot(const Context& context, int slot, internal::CacheEntry* entry) const;
  // The cache slot of output `index` (for Diagram's input routes).
  int output_slot(int index) const { return output_slots_[index]; }
  friend class System;   // reads routed inputs through EvalCacheSlot
  friend class Diagram;  // resolves input routes (output_slot)
  static void ValidateTiming(const System& system, double period, double offset, const char* what);

  // Cache slots in declaration order; outputs and cache entries map onto them.
  std::vector<CacheDeclaration> cache_slots_;
  std::vector<int> output_slots_;
  std::vector<int> entry_slots_;
  std::vector<OutputDependencies> output_dependencies_;
  Eigen::VectorXd continuous_default_;
  Eigen::VectorXd discrete_default_;
  std::vector<std::string> parameter_names_;
  std::vector<Eigen::VectorXd> parameter_defaults_;
  std::vector<std::unique_ptr<AbstractValue>> abstract_defaults_;
  std::vector<std::unique_ptr<AbstractValue>> scratch_defaults_;
  std::vector<PeriodicDiscreteUpdateEvent> discrete_updates_;
  std::vector<PeriodicUnrestrictedUpdateEvent> unrestricted_updates_;
  std::vector<PublishEvent> publish_events_;
  std::vector<WitnessFunction> witnesses_;
};

}  // namespace safedock
