#include "safedock/diagrams/diagram_builder.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <boost/core/demangle.hpp>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/strong_components.hpp>
#include <boost/graph/topological_sort.hpp>

namespace safedock {

namespace {

std::string ShortTypeName(const System& s) {
  std::string name = boost::core::demangle(typeid(s).name());
  const auto colon = name.rfind("::");
  if (colon != std::string::npos) name = name.substr(colon + 2);
  return name;
}

}  // namespace

DiagramBuilder::DiagramBuilder(std::string name) : name_(std::move(name)) {}

DiagramBuilder::~DiagramBuilder() = default;

void DiagramBuilder::ThrowIfBuilt() const {
  if (built_) throw std::logic_error("DiagramBuilder '" + name_ + "' was already built; make a new builder");
}

void DiagramBuilder::AddSystemImpl(std::unique_ptr<System> system) {
  ThrowIfBuilt();
  if (!system) throw std::invalid_argument("DiagramBuilder '" + name_ + "': AddSystem got a null system");
  if (system->get_parent_system() != nullptr) {
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': system '" + system->GetSystemPathname() +
                                "' already belongs to a diagram");
  }
  for (const auto& s : systems_) {
    if (s.get() == system.get()) throw std::invalid_argument("DiagramBuilder '" + name_ + "': system added twice");
  }
  if (system->get_name().empty()) system->set_name(ShortTypeName(*system) + "_" + std::to_string(systems_.size()));
  connections_.emplace_back(system->num_input_ports());
  input_exported_as_.emplace_back(system->num_input_ports(), -1);
  systems_.push_back(std::move(system));
}

int DiagramBuilder::IndexOf(const System& system, const char* what) const {
  for (size_t k = 0; k < systems_.size(); ++k) {
    if (systems_[k].get() == &system) return static_cast<int>(k);
  }
  throw std::invalid_argument("DiagramBuilder '" + name_ + "': " + what + " belongs to system '" +
                              system.GetSystemPathname() + "', which was not added to this builder");
}

void DiagramBuilder::Connect(const OutputPort& source, const InputPort& destination) {
  ThrowIfBuilt();
  const int src = IndexOf(source.get_system(), source.GetDescription().c_str());
  const int dst = IndexOf(destination.get_system(), destination.GetDescription().c_str());
  if (source.size() != destination.size()) {
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': cannot connect " + source.GetDescription() +
                                " (size " + std::to_string(source.size()) + ") to " + destination.GetDescription() +
                                " (size " + std::to_string(destination.size()) + ")");
  }
  auto& slot = connections_[dst][destination.get_index()];
  if (slot.has_value() || input_exported_as_[dst][destination.get_index()] >= 0) {
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': " + destination.GetDescription() +
                                " is already connected");
  }
  slot = PortRef{src, source.get_index()};
}

void DiagramBuilder::Connect(const System& source, const System& destination) {
  if (source.num_output_ports() != 1 || destination.num_input_ports() != 1) {
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': Connect(system, system) needs one output on '" +
                                source.get_name() + "' (it has " + std::to_string(source.num_output_ports()) +
                                ") and one input on '" + destination.get_name() + "' (it has " +
                                std::to_string(destination.num_input_ports()) + ")");
  }
  Connect(source.get_output_port(0), destination.get_input_port(0));
}

int DiagramBuilder::ExportInput(const InputPort& input, std::string name) {
  ThrowIfBuilt();
  if (name.empty()) name = input.get_name();
  for (const auto& e : inputs_) {
    if (e.name == name) {
      throw std::invalid_argument("DiagramBuilder '" + name_ + "': a diagram input called '" + name +
                                  "' already exists; use ConnectInput to feed it to " + input.GetDescription());
    }
  }
  inputs_.push_back({name, input.size(), {}});
  const int index = static_cast<int>(inputs_.size()) - 1;
  ConnectInput(index, input);
  return index;
}

void DiagramBuilder::ConnectInput(int diagram_input, const InputPort& input) {
  ThrowIfBuilt();
  if (diagram_input < 0 || diagram_input >= static_cast<int>(inputs_.size())) {
    throw std::out_of_range("DiagramBuilder '" + name_ + "': no exported input " + std::to_string(diagram_input));
  }
  const int dst = IndexOf(input.get_system(), input.GetDescription().c_str());
  ExportedInput& e = inputs_[diagram_input];
  if (e.size != input.size()) {
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': diagram input '" + e.name + "' has size " +
                                std::to_string(e.size) + " but " + input.GetDescription() + " has size " +
                                std::to_string(input.size()));
  }
  if (connections_[dst][input.get_index()].has_value() || input_exported_as_[dst][input.get_index()] >= 0) {
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': " + input.GetDescription() + " is already connected");
  }
  input_exported_as_[dst][input.get_index()] = diagram_input;
  e.destinations.push_back({dst, input.get_index()});
}

int DiagramBuilder::ExportOutput(const OutputPort& output, std::string name) {
  ThrowIfBuilt();
  if (name.empty()) name = output.get_name();
  for (const auto& e : outputs_) {
    if (e.name == name) {
      throw std::invalid_argument("DiagramBuilder '" + name_ + "': a diagram output called '" + name + "' already exists");
    }
  }
  outputs_.push_back({name, {IndexOf(output.get_system(), output.GetDescription().c_str()), output.get_index()}});
  return static_cast<int>(outputs_.size()) - 1;
}

std::vector<System*> DiagramBuilder::GetSystems() const {
  std::vector<System*> out;
  for (const auto& s : systems_) out.push_back(s.get());
  return out;
}

struct DiagramBuilder::PortGraph {
  explicit PortGraph(int n, int vertices)
      : graph(vertices), in_base(n), out_base(n), vertex_names(vertices), vertex_system(vertices),
        num_vertices(vertices) {}
  boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS> graph;
  std::vector<int> in_base, out_base;    // [system]: vertex of its first input / output port
  std::vector<std::string> vertex_names;  // "input 'u' of 'gain'", for messages
  std::vector<int> vertex_system;         // [vertex]: the system the port belongs to
  int num_vertices;
};

void DiagramBuilder::CheckUniqueNames() const {
  std::map<std::string, int> names;
  for (int k = 0; k < static_cast<int>(systems_.size()); ++k) {
    auto [it, fresh] = names.emplace(systems_[k]->get_name(), k);
    if (!fresh) {
      throw std::invalid_argument("DiagramBuilder '" + name_ + "': two systems are called '" + it->first +
                                  "' (systems " + std::to_string(it->second) + " and " + std::to_string(k) +
                                  "); names must be unique within a diagram");
    }
  }
}

// Every input connected or exported.
std::vector<std::vector<Diagram::InputSource>> DiagramBuilder::InputSources() const {
  const int n = static_cast<int>(systems_.size());
  std::vector<std::vector<Diagram::InputSource>> sources(n);
  for (int k = 0; k < n; ++k) {
    const System& s = *systems_[k];
    for (int p = 0; p < s.num_input_ports(); ++p) {
      Diagram::InputSource src;
      if (connections_[k][p].has_value()) {
        src.system = connections_[k][p]->system;
        src.port = connections_[k][p]->port;
      } else if (input_exported_as_[k][p] >= 0) {
        src.from_diagram_input = true;
        src.port = input_exported_as_[k][p];
      } else {
        throw std::invalid_argument("DiagramBuilder '" + name_ + "': input port '" + s.get_input_port(p).get_name() +
                                    "' of system '" + s.get_name() +
                                    "' is not connected; Connect() it to an output or ExportInput() it");
      }
      sources[k].push_back(src);
    }
  }
  return sources;
}

// Edges along connections and along each subsystem's direct feedthrough.
DiagramBuilder::PortGraph DiagramBuilder::MakePortGraph(
    const std::vector<std::vector<Diagram::InputSource>>& sources) const {
  const int n = static_cast<int>(systems_.size());
  int vertices = 0;
  for (const auto& s : systems_) vertices += s->num_input_ports() + s->num_output_ports();
  PortGraph g(n, vertices);
  for (int k = 0, next = 0; k < n; ++k) {
    g.in_base[k] = next;
    next += systems_[k]->num_input_ports();
    g.out_base[k] = next;
    next += systems_[k]->num_output_ports();
  }
  for (int k = 0; k < n; ++k) {
    const System& s = *systems_[k];
    for (int p = 0; p < s.num_input_ports(); ++p) {
      g.vertex_names[g.in_base[k] + p] = "input '" + s.get_input_port(p).get_name() + "' of '" + s.get_name() + "'";
      g.vertex_system[g.in_base[k] + p] = k;
      if (!sources[k][p].from_diagram_input) {
        boost::add_edge(g.out_base[sources[k][p].system] + sources[k][p].port, g.in_base[k] + p, g.graph);
      }
    }
    for (int o = 0; o < s.num_output_ports(); ++o) {
      g.vertex_names[g.out_base[k] + o] = "output '" + s.get_output_port(o).get_name() + "' of '" + s.get_name() + "'";
      g.vertex_system[g.out_base[k] + o] = k;
      const std::vector<bool> through = s.DirectFeedthroughInputs(o);
      for (int p = 0; p < s.num_input_ports(); ++p) {
        if (through[p]) boost::add_edge(g.in_base[k] + p, g.out_base[k] + o, g.graph);
      }
    }
  }
  return g;
}

// An algebraic loop is a strongly connected component with more than one vertex;
// the message names the shortest cycle through its first vertex.
void DiagramBuilder::ThrowIfAlgebraicLoop(const PortGraph& g) const {
  std::vector<int> component(g.num_vertices);
  const int num_components = boost::strong_components(g.graph, component.data());
  std::vector<int> component_size(num_components, 0);
  for (int v = 0; v < g.num_vertices; ++v) ++component_size[component[v]];
  for (int v = 0; v < g.num_vertices; ++v) {
    if (component_size[component[v]] < 2) continue;
    // The shortest cycle through v inside its component (breadth first).
    std::vector<int> parent(g.num_vertices, -1);
    std::vector<int> queue{v};
    for (size_t head = 0; head < queue.size() && parent[v] < 0; ++head) {
      const int u = queue[head];
      for (auto [e, end] = boost::out_edges(u, g.graph); e != end; ++e) {
        const int w = static_cast<int>(boost::target(*e, g.graph));
        if (component[w] != component[v] || parent[w] >= 0) continue;
        parent[w] = u;
        if (w == v) break;
        queue.push_back(w);
      }
    }
    std::vector<int> path{v};
    for (int u = parent[v]; u != v; u = parent[u]) path.push_back(u);
    std::string cycle = g.vertex_names[v];
    for (auto it = path.rbegin(); it != path.rend(); ++it) cycle += " -> " + g.vertex_names[*it];
    throw std::invalid_argument("DiagramBuilder '" + name_ + "': algebraic loop (a cycle of direct feedthrough): " +
                                cycle);
  }
}

// Systems by the first appearance of their ports in a topological order of the
// (acyclic) port graph; systems without ports last.
std::vector<int> DiagramBuilder::EvaluationOrder(const PortGraph& g) const {
  const int n = static_cast<int>(systems_.size());
  std::vector<int> reverse_topological;
  boost::topological_sort(g.graph, std::back_inserter(reverse_topological));
  std::vector<int> order;
  std::vector<bool> placed(n, false);
  for (auto it = reverse_topological.rbegin(); it != reverse_topological.rend(); ++it) {
    const int k = g.vertex_system[*it];
    if (!placed[k]) {
      placed[k] = true;
      order.push_back(k);
    }
  }
  for (int k = 0; k < n; ++k) if (!placed[k]) order.push_back(k);
  return order;
}

// [exported output][exported input]: whether the input reaches the output.
std::vector<std::vector<bool>> DiagramBuilder::DiagramFeedthrough(const PortGraph& g) const {
  std::vector<std::vector<bool>> reaches(inputs_.size(), std::vector<bool>(g.num_vertices, false));
  for (size_t i = 0; i < inputs_.size(); ++i) {
    std::vector<int> stack;
    for (const PortRef& d : inputs_[i].destinations) stack.push_back(g.in_base[d.system] + d.port);
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      if (reaches[i][u]) continue;
      reaches[i][u] = true;
      for (auto [e, end] = boost::out_edges(u, g.graph); e != end; ++e) {
        stack.push_back(static_cast<int>(boost::target(*e, g.graph)));
      }
    }
  }
  std::vector<std::vector<bool>> feedthrough(outputs_.size(), std::vector<bool>(inputs_.size(), false));
  for (size_t o = 0; o < outputs_.size(); ++o) {
    const int v = g.out_base[outputs_[o].source.system] + outputs_[o].source.port;
    for (size_t i = 0; i < inputs_.size(); ++i) feedthrough[o][i] = reaches[i][v];
  }
  return feedthrough;
}

std::unique_ptr<Diagram> DiagramBuilder::Build() {
  ThrowIfBuilt();
  if (systems_.empty()) throw std::logic_error("DiagramBuilder '" + name_ + "': nothing to build, no system was added");
  CheckUniqueNames();
  std::vector<std::vector<Diagram::InputSource>> sources = InputSources();
  const PortGraph graph = MakePortGraph(sources);
  ThrowIfAlgebraicLoop(graph);
  std::vector<int> order = EvaluationOrder(graph);
  std::vector<std::vector<bool>> feedthrough = DiagramFeedthrough(graph);

  std::vector<Diagram::OutputSource> output_sources;
  std::vector<std::pair<std::string, int>> input_ports, output_ports;
  for (const auto& e : inputs_) input_ports.emplace_back(e.name, e.size);
  for (const auto& e : outputs_) {
    output_sources.push_back({e.source.system, e.source.port});
    output_ports.emplace_back(e.name, systems_[e.source.system]->get_output_port(e.source.port).size());
  }
  built_ = true;
  return std::unique_ptr<Diagram>(new Diagram(name_, input_ports, output_ports, std::move(systems_), std::move(sources),
                                              std::move(output_sources), std::move(feedthrough), std::move(order)));
}

}  // namespace safedock
