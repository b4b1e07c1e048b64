#pragma once
/// @file
/// Context: everything that changes while a System runs (time, state, parameters,
/// fixed input values and the cache of computed port values).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "safedock/systems/framework/abstract_value.h"

namespace safedock {

class Context;
class System;
class LeafSystem;
class Diagram;
class Simulator;

/// A read-only view of a contiguous piece of a Context's numeric storage.
using ConstVectorView = Eigen::Map<const Eigen::VectorXd>;
/// A writable view of a contiguous piece of a Context's numeric storage.
using VectorView = Eigen::Map<Eigen::VectorXd>;

namespace internal {

/// One cached vector value (an output port or a declared cache entry of a leaf).
struct CacheEntry {
  Eigen::VectorXd value;
  std::uint64_t epoch = 0;  ///< storage epoch at which `value` was computed; 0 = never
  bool computing = false;   ///< set while its calculator runs (catches hidden loops)
};

/// Where a leaf's input port finds its value when it is wired, through any nesting
/// of diagrams, to a leaf's output: that leaf, its context and the output's cache
/// slot. Resolved once when the context tree is allocated, so that reading such an
/// input costs one cache check; unresolved (source null) for inputs that come from
/// a diagram's exported input, which take the general path.
struct InputRoute {
  const LeafSystem* source = nullptr;
  const Context* context = nullptr;
  int slot = -1;
};

/// The numeric storage shared by a root Context and all of its subcontexts. The
/// continuous and discrete states of a diagram are single vectors; every subsystem's
/// Context is a window onto them.
struct ContextStorage {
  double time = 0.0;
  Eigen::VectorXd continuous_state;
  Eigen::VectorXd discrete_state;
  std::vector<CacheEntry> cache;
  /// Bumped by every change of time, state, parameters or fixed inputs. A cache
  /// entry is valid iff its epoch equals this.
  std::uint64_t epoch = 1;
};

}  // namespace internal

/// The run-time data of one System: time, continuous state, discrete state,
/// abstract state, numeric parameters, fixed input values and the cache. Systems are
/// immutable; one System may be run in many Contexts at once (one per thread).
/// A Diagram's Context holds one subcontext per subsystem; all of them share the
/// root's storage. Create one with System::CreateDefaultContext().
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  /// The System this Context belongs to.
  const System& get_system() const { return *system_; }

  /// Simulation time in seconds (shared by the whole tree).
  double get_time() const { return storage_->time; }
  /// Sets the time (seconds); invalidates the cache.
  void SetTime(double t);

  /// Number of continuous state variables of this (sub)system.
  int num_continuous_states() const { return xc_size_; }
  /// This system's continuous state.
  ConstVectorView get_continuous_state_vector() const {
    return ConstVectorView(storage_->continuous_state.data() + xc_start_, xc_size_);
  }
  /// This system's continuous state, writable; invalidates the cache.
  VectorView get_mutable_continuous_state_vector();
  /// Sets this system's continuous state; throws if the size differs.
  void SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x);

  /// Number of discrete state variables of this (sub)system.
  int num_discrete_states() const { return xd_size_; }
  /// This system's discrete state.
  ConstVectorView get_discrete_state_vector() const {
    return ConstVectorView(storage_->discrete_state.data() + xd_start_, xd_size_);
  }
  /// This system's discrete state, writable; invalidates the cache.
  VectorView get_mutable_discrete_state_vector();
  /// Sets this system's discrete state; throws if the size differs.
  void SetDiscreteState(const Eigen::Ref<const Eigen::VectorXd>& xd);

  /// Number of numeric parameter vectors of this leaf's context.
  int num_numeric_parameters() const { return static_cast<int>(parameters_.size()); }
  /// Numeric parameter vector `index` of a leaf system.
  const Eigen::VectorXd& get_numeric_parameter(int index) const;
  /// Numeric parameter vector `index`, writable; invalidates the cache.
  Eigen::VectorXd& get_mutable_numeric_parameter(int index);

  /// Abstract state `index` of a leaf system, as a T.
  template <class T>
  const T& get_abstract_state(int index) const {
    return abstract_state_at(index).get_value<T>();
  }
  /// Abstract state `index`, writable; invalidates the cache.
  template <class T>
  T& get_mutable_abstract_state(int index) {
    Invalidate();
    return abstract_state_at(index).get_mutable_value<T>();
  }
  /// Number of abstract state values of this leaf's context.
  int num_abstract_states() const { return static_cast<int>(abstract_state_.size()); }

  /// Per-context scratch storage `index` of a leaf (e.g. a log). It is not state:
  /// changing it does not invalidate the cache, and event handlers that only publish
  /// may write it through a const Context.
  template <class T>
  T& get_scratch(int index) const {
    return scratch_at(index).get_mutable_value<T>();
  }

  /// Fixes input port `index` of this context's system to `value` (its size must match).
  void FixInputPort(int index, const Eigen::Ref<const Eigen::VectorXd>& value);
  /// Whether input port `index` has a fixed value in this context.
  bool has_fixed_input(int index) const;

  /// Number of subcontexts (the subsystems of a Diagram; 0 for a leaf).
  int num_subcontexts() const { return static_cast<int>(children_.size()); }
  /// Subcontext `i` (the i-th subsystem's context, in the Diagram's order).
  const Context& get_subcontext(int i) const {
    if (i < 0 || i >= num_subcontexts()) ThrowNoSubcontext(i);
    return *children_[i];
  }
  /// Subcontext `i`, writable.
  Context& get_mutable_subcontext(int i) {
    if (i < 0 || i >= num_subcontexts()) ThrowNoSubcontext(i);
    return *children_[i];
  }
  /// The parent (Diagram) context, or nullptr for the root.
  const Context* get_parent() const { return parent_; }

  /// A deep copy of a root context (time, states, parameters, fixed inputs,
  /// scratch), with an empty cache. Throws for a subcontext.
  std::unique_ptr<Context> Clone() const;
  /// Copies time, states, parameters and fixed inputs from `other`, a context of the
  /// same system.
  void SetTimeStateAndParametersFrom(const Context& other);

  /// Marks every cached value out of date. Called by every mutator; call it yourself
  /// only after writing through a view obtained earlier.
  void Invalidate() { ++storage_->epoch; }

 private:
  friend class System;
  friend class LeafSystem;
  friend class Diagram;
  friend class Simulator;

  explicit Context(const System* system) : system_(system) {}

  [[noreturn]] void ThrowNoSubcontext(int i) const;
  AbstractValue& abstract_state_at(int index);
  const AbstractValue& abstract_state_at(int index) const;
  AbstractValue& scratch_at(int index) const;
  void BindStorage(internal::ContextStorage* storage);
  void CopyValuesFrom(const Context& other);

  const System* system_;
  Context* parent_ = nullptr;
  int index_in_parent_ = -1;
  std::unique_ptr<internal::ContextStorage> owned_storage_;  // the root only
  internal::ContextStorage* storage_ = nullptr;
  int xc_start_ = 0, xc_size_ = 0;
  int xd_start_ = 0, xd_size_ = 0;
  int cache_start_ = 0, cache_size_ = 0;
  std::vector<std::optional<Eigen::VectorXd>> fixed_inputs_;
  std::vector<internal::InputRoute> input_routes_;  // a leaf's wired inputs (see InputRoute)
  std::vector<Eigen::VectorXd> parameters_;
  std::vector<std::unique_ptr<AbstractValue>> abstract_state_;
  std::vector<std::unique_ptr<AbstractValue>> scratch_;
  std::vector<std::unique_ptr<Context>> children_;
  // Set only while a leaf's output dependencies are probed: records input reads.
  std::vector<int>* input_read_log_ = nullptr;
};

}  // namespace safedock
