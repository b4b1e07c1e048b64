#pragma once
/// @file
/// DiagramBuilder: adds systems, connects ports and builds a Diagram.

#include <memory>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "safedock/diagrams/diagram.h"

namespace safedock {

/// Collects subsystems and connections, then validates them and builds a Diagram.
/// Build() rejects unconnected inputs, duplicate names and algebraic loops with
/// messages naming the systems and ports involved; Connect() rejects size mismatches
/// and doubly connected inputs at once.
class DiagramBuilder {
 public:
  /// A builder for a diagram called `name`.
  explicit DiagramBuilder(std::string name = "diagram");
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;
  ~DiagramBuilder();

  /// Adds `system` (the diagram will own it) and returns a pointer to it. An unnamed
  /// system is named after its type and position.
  template <class S>
  S* AddSystem(std::unique_ptr<S> system) {
    S* raw = system.get();
    AddSystemImpl(std::unique_ptr<System>(std::move(system)));
    return raw;
  }
  /// Constructs an S from `args` and adds it.
  template <class S, class... Args>
  S* AddSystem(Args&&... args) {
    return AddSystem(std::make_unique<S>(std::forward<Args>(args)...));
  }

  /// Connects `source` (an output of an added system) to `destination` (an input of
  /// an added system). Sizes must match; an input takes one connection.
  void Connect(const OutputPort& source, const InputPort& destination);
  /// Connects the only output of `source` to the only input of `destination`.
  void Connect(const System& source, const System& destination);
  /// Makes `input` an input of the diagram, called `name` (default: the port's name);
  /// returns the diagram input's index.
  int ExportInput(const InputPort& input, std::string name = "");
  /// Feeds the already exported diagram input `diagram_input` to `input` as well.
  void ConnectInput(int diagram_input, const InputPort& input);
  /// Makes `output` an output of the diagram, called `name` (default: the port's
  /// name); returns the diagram output's index.
  int ExportOutput(const OutputPort& output, std::string name = "");

  /// Validates and builds the diagram. The builder is empty afterwards.
  std::unique_ptr<Diagram> Build();

  /// The systems added so far.
  std::vector<System*> GetSystems() const;

 private:
  struct PortRef {
    int system;
    int port;
  };
  struct ExportedInput {
    std::string name;
    int size;
    std::vector<PortRef> destinations;
  };
  struct ExportedOutput {
    std::string name;
    PortRef source;
  };

  // Build()'s port graph: a vertex per subsystem port (Boost.Graph, defined in the .cc).
  struct PortGraph;

  void AddSystemImpl(std::unique_ptr<System> system);
  int IndexOf(const System& system, const char* what) const;
  void ThrowIfBuilt() const;

  // The steps of Build(), in order; each throws naming what is wrong.
  void CheckUniqueNames() const;
  std::vector<std::vector<Diagram::InputSource>> InputSources() const;
  PortGraph MakePortGraph(const std::vector<std::vector<Diagram::InputSource>>& sources) const;
  void ThrowIfAlgebraicLoop(const PortGraph& graph) const;
  std::vector<int> EvaluationOrder(const PortGraph& graph) const;
  std::vector<std::vector<bool>> DiagramFeedthrough(const PortGraph& graph) const;

  std::string name_;
  bool built_ = false;
  std::vector<std::unique_ptr<System>> systems_;
  // connections_[destination system][destination port] = source, if connected.
  std::vector<std::vector<std::optional<PortRef>>> connections_;
  std::vector<std::vector<int>> input_exported_as_;  // -1 if not exported
  std::vector<ExportedInput> inputs_;
  std::vector<ExportedOutput> outputs_;
};

}  // namespace safedock
