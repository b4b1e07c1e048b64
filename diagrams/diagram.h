#pragma once
/// @file
/// Diagram: a System made of connected subsystems. Build one with DiagramBuilder.

#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "safedock/systems/framework/system.h"

namespace safedock {

class DiagramBuilder;

/// A block diagram: subsystems whose inputs are wired to siblings' outputs or to the
/// diagram's exported inputs. A Diagram is a System, so diagrams nest. Its Context
/// holds one subcontext per subsystem. Immutable once built.
class Diagram final : public System {
 public:
  ~Diagram() override;

  /// Number of direct subsystems.
  int num_subsystems() const { return static_cast<int>(subsystems_.size()); }
  /// Direct subsystem `index`, in the order they were added.
  const System& get_subsystem(int index) const;
  /// The direct subsystem called `name`; throws listing the names if there is none.
  const System& GetSubsystemByName(std::string_view name) const;
  /// The context of `subsystem` (a direct or nested subsystem) inside `context`.
  const Context& GetSubsystemContext(const System& subsystem, const Context& context) const;
  /// The context of `subsystem` inside `context`, writable.
  Context& GetMutableSubsystemContext(const System& subsystem, Context* context) const;
  /// Direct subsystems in an order in which every subsystem comes after the ones
  /// its direct-feedthrough inputs depend on (a topological order).
  const std::vector<int>& evaluation_order() const { return evaluation_order_; }

  std::vector<bool> DirectFeedthroughInputs(int output) const override;
  void AppendLeafSystems(std::vector<const LeafSystem*>* leaves) const override;

 private:
  friend class DiagramBuilder;

  /// Where a subsystem input's value comes from.
  struct InputSource {
    bool from_diagram_input = false;  ///< else from a sibling's output
    int system = -1;                  ///< sibling index (if not from_diagram_input)
    int port = -1;                    ///< sibling output index, or diagram input index
  };
  /// A subsystem output exported as a diagram output.
  struct OutputSource {
    int system;
    int port;
  };

  Diagram(std::string name, const std::vector<std::pair<std::string, int>>& input_ports,
          const std::vector<std::pair<std::string, int>>& output_ports,
          std::vector<std::unique_ptr<System>> subsystems,
          std::vector<std::vector<InputSource>> input_sources, std::vector<OutputSource> output_sources,
          std::vector<std::vector<bool>> feedthrough, std::vector<int> evaluation_order);
  std::unique_ptr<Context> DoAllocateContext(ContextSizes* sizes) const override;
  void DoSetDefaultContext(Context* context) const override;
  void DoCalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const override;
  const Eigen::VectorXd& DoEvalVectorOutput(const Context& context, int index) const override;
  const Eigen::VectorXd& DoEvalSubsystemInput(const Context& context, int child, int port) const override;
  void DoAppendGraphviz(const std::string& id, std::string* out) const override;
  // Points every leaf child's input that a sibling's output feeds at the leaf that
  // computes that output (through nested diagrams), in `context` (this diagram's).
  void ResolveInputRoutes(Context* context) const;
  // The leaf, context and cache slot behind output `port` of subsystem `system`.
  internal::InputRoute RouteToOutput(int system, int port, const Context& context) const;
  // Path of subcontext indices from this diagram to a (nested) subsystem.
  const std::vector<int>& PathTo(const System& subsystem) const;

  std::vector<std::unique_ptr<System>> subsystems_;
  std::vector<std::vector<InputSource>> input_sources_;  // [subsystem][input port]
  std::vector<OutputSource> output_sources_;             // [diagram output]
  std::vector<std::vector<bool>> feedthrough_;           // [diagram output][diagram input]
  std::vector<int> evaluation_order_;
  std::vector<int> with_continuous_state_;  // subsystems with continuous state, in evaluation order
  std::unordered_map<const System*, std::vector<int>> paths_;
};

}  // namespace safedock
