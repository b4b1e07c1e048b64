#pragma once
/// @file
/// System: the base of every block (LeafSystem) and of block diagrams (Diagram).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "safedock/systems/framework/context.h"
#include "safedock/systems/framework/input_port.h"
#include "safedock/systems/framework/output_port.h"

namespace safedock {

class LeafSystem;

/// A block with named vector input and output ports, optional continuous and
/// discrete state, and no mutable data of its own: everything that changes lives in a
/// Context. Subclass LeafSystem to write a block; use DiagramBuilder to compose them.
class System {
 public:
  System(const System&) = delete;
  System& operator=(const System&) = delete;
  virtual ~System();

  /// The system's name (unique among its siblings in a Diagram).
  const std::string& get_name() const { return name_; }
  /// Renames the system; only before it is added to a Diagram.
  void set_name(std::string name);
  /// The path of names from the root diagram, e.g. "docking/plant".
  std::string GetSystemPathname() const;
  /// The Diagram that owns this system, or nullptr.
  const System* get_parent_system() const { return parent_; }

  /// Number of input ports.
  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  /// Number of output ports.
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  /// Input port `index`; throws std::out_of_range naming the system if there is none.
  const InputPort& get_input_port(int index) const;
  /// Output port `index`; throws std::out_of_range naming the system if there is none.
  const OutputPort& get_output_port(int index) const;
  /// The input port called `name`; throws std::invalid_argument listing the names.
  const InputPort& GetInputPort(std::string_view name) const;
  /// The output port called `name`; throws std::invalid_argument listing the names.
  const OutputPort& GetOutputPort(std::string_view name) const;
  /// Whether an input port called `name` exists.
  bool HasInputPort(std::string_view name) const;
  /// Whether an output port called `name` exists.
  bool HasOutputPort(std::string_view name) const;

  /// Total number of continuous state variables (a Diagram: of all subsystems).
  int num_continuous_states() const { return num_continuous_states_; }
  /// Total number of discrete state variables (a Diagram: of all subsystems).
  int num_discrete_states() const { return num_discrete_states_; }

  /// A new Context holding this system's default time (0), state and parameters.
  std::unique_ptr<Context> CreateDefaultContext() const;
  /// Resets `context`'s state, parameters and abstract state to their defaults.
  void SetDefaultContext(Context* context) const;

  /// Writes d/dt of the continuous state into `derivatives` (size
  /// num_continuous_states()). Throws, naming the block and the time, if a derivative
  /// is not finite.
  void CalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const;

  /// The value at input port `index` in `context`.
  const Eigen::VectorXd& EvalVectorInput(const Context& context, int index) const;
  /// The value of output port `index` in `context` (cached).
  const Eigen::VectorXd& EvalVectorOutput(const Context& context, int index) const;

  /// Whether output `output` depends directly (algebraically) on input `input`.
  bool HasDirectFeedthrough(int input, int output) const;
  /// For output `output`, which inputs it depends on directly (one flag per input).
  virtual std::vector<bool> DirectFeedthroughInputs(int output) const = 0;

  /// The system as a GraphViz digraph (a Diagram: its blocks and connections).
  std::string GetGraphvizString() const;

  /// Appends the leaf systems of this system in depth-first order (a leaf: itself).
  virtual void AppendLeafSystems(std::vector<const LeafSystem*>* leaves) const = 0;
  /// Appends the contexts of the leaves, in the order of AppendLeafSystems.
  static void AppendLeafContexts(Context* context, std::vector<Context*>* leaf_contexts);

  /// Throws std::logic_error unless `context` belongs to this system.
  void ValidateContext(const Context& context) const {
    if (context.system_ != this) ThrowWrongContext(context);
  }

 protected:
  /// Counts the storage a context tree needs while it is allocated.
  struct ContextSizes {
    int continuous = 0;
    int discrete = 0;
    int cache = 0;
  };

  explicit System(std::string name);

  /// Adds an input port (name unique, size >= 0); for subclasses' declarations.
  InputPort& AddInputPort(std::string name, int size);
  /// Adds an output port (name unique, size >= 0); for subclasses' declarations.
  OutputPort& AddOutputPort(std::string name, int size);
  /// Adds to the declared state sizes (for subclasses' declarations).
  void AddStateSizes(int continuous, int discrete);

  /// Allocates this system's context (and, for a Diagram, its subcontexts), taking
  /// state and cache slots from `sizes`.
  virtual std::unique_ptr<Context> DoAllocateContext(ContextSizes* sizes) const = 0;
  /// Sets defaults in an allocated, storage-bound context.
  virtual void DoSetDefaultContext(Context* context) const = 0;
  /// Computes derivatives; the Context and the size are already checked.
  virtual void DoCalcTimeDerivatives(const Context& context,
                                     Eigen::Ref<Eigen::VectorXd> derivatives) const = 0;
  /// Computes or fetches output `index`; the Context is already checked.
  virtual const Eigen::VectorXd& DoEvalVectorOutput(const Context& context, int index) const = 0;
  /// For a Diagram: the value arriving at input `port` of subsystem `child`.
  virtual const Eigen::VectorXd& DoEvalSubsystemInput(const Context& context, int child,
                                                      int port) const;
  /// Appends GraphViz statements drawing this system; `id` is a unique prefix.
  virtual void DoAppendGraphviz(const std::string& id, std::string* out) const;

  /// Helpers for subclasses that build context trees.
  static Context* NewContext(const System* system) { return new Context(system); }
  static void AdoptSubcontext(Context* parent, std::unique_ptr<Context> child, int index);
  static internal::ContextStorage& storage(const Context& c) { return *c.storage_; }
  [[noreturn]] void ThrowWrongContext(const Context& context) const;

  /// Forwarders that let a Diagram call its subsystems' protected hooks.
  static std::unique_ptr<Context> AllocateContextOf(const System& s, ContextSizes* sizes) {
    return s.DoAllocateContext(sizes);
  }
  static void SetDefaultContextOf(const System& s, Context* c) { s.DoSetDefaultContext(c); }
  static void AppendGraphvizOf(const System& s, const std::string& id, std::string* out) {
    s.DoAppendGraphviz(id, out);
  }
  /// Context bookkeeping for subclasses that build context trees.
  static void SetContextRanges(Context* c, int xc_start, int xc_size, int xd_start, int xd_size, int num_inputs) {
    c->xc_start_ = xc_start;
    c->xc_size_ = xc_size;
    c->xd_start_ = xd_start;
    c->xd_size_ = xd_size;
    c->fixed_inputs_.resize(num_inputs);
  }
  static int continuous_start(const Context& c) { return c.xc_start_; }

  /// Sets `child`'s parent; used by Diagram when it takes ownership.
  static void SetParent(System* child, const System* parent) { child->parent_ = parent; }

 private:
  std::string name_;
  const System* parent_ = nullptr;
  std::vector<std::unique_ptr<InputPort>> inputs_;
  std::vector<std::unique_ptr<OutputPort>> outputs_;
  int num_continuous_states_ = 0;
  int num_discrete_states_ = 0;
};

}  // namespace safedock
