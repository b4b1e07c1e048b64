#include "safedock/diagrams/diagram.h"

#include <stdexcept>

#include "safedock/systems/framework/leaf_system.h"

namespace safedock {

Diagram::Diagram(std::string name, const std::vector<std::pair<std::string, int>>& input_ports,
                 const std::vector<std::pair<std::string, int>>& output_ports,
                 std::vector<std::unique_ptr<System>> subsystems,
                 std::vector<std::vector<InputSource>> input_sources, std::vector<OutputSource> output_sources,
                 std::vector<std::vector<bool>> feedthrough, std::vector<int> evaluation_order)
    : System(std::move(name)),
      subsystems_(std::move(subsystems)),
      input_sources_(std::move(input_sources)),
      output_sources_(std::move(output_sources)),
      feedthrough_(std::move(feedthrough)),
      evaluation_order_(std::move(evaluation_order)) {
  for (const auto& [port_name, size] : input_ports) AddInputPort(port_name, size);
  for (const auto& [port_name, size] : output_ports) AddOutputPort(port_name, size);
  for (int k = 0; k < num_subsystems(); ++k) {
    System* child = subsystems_[k].get();
    SetParent(child, this);
    AddStateSizes(child->num_continuous_states(), child->num_discrete_states());
    paths_[child] = {k};
    if (const auto* sub = dynamic_cast<const Diagram*>(child)) {
      for (const auto& [nested, path] : sub->paths_) {
        std::vector<int> full{k};
        full.insert(full.end(), path.begin(), path.end());
        paths_[nested] = std::move(full);
      }
    }
  }
  for (int k : evaluation_order_) {
    if (subsystems_[k]->num_continuous_states() > 0) with_continuous_state_.push_back(k);
  }
}

Diagram::~Diagram() = default;

const System& Diagram::get_subsystem(int index) const {
  if (index < 0 || index >= num_subsystems()) {
    throw std::out_of_range("diagram '" + GetSystemPathname() + "' has no subsystem " + std::to_string(index));
  }
  return *subsystems_[index];
}

const System& Diagram::GetSubsystemByName(std::string_view name) const {
  std::string names;
  for (const auto& s : subsystems_) {
    if (s->get_name() == name) return *s;
    names += (names.empty() ? "'" : ", '") + s->get_name() + "'";
  }
  throw std::invalid_argument("diagram '" + GetSystemPathname() + "' has no subsystem '" + std::string(name) +
                              "'; it has " + names);
}

const std::vector<int>& Diagram::PathTo(const System& subsystem) const {
  auto it = paths_.find(&subsystem);
  if (it == paths_.end()) {
    throw std::invalid_argument("system '" + subsystem.GetSystemPathname() + "' is not part of diagram '" +
                                GetSystemPathname() + "'");
  }
  return it->second;
}

const Context& Diagram::GetSubsystemContext(const System& subsystem, const Context& context) const {
  ValidateContext(context);
  const Context* c = &context;
  for (int k : PathTo(subsystem)) c = &c->get_subcontext(k);
  return *c;
}

Context& Diagram::GetMutableSubsystemContext(const System& subsystem, Context* context) const {
  return const_cast<Context&>(GetSubsystemContext(subsystem, *context));
}

std::vector<bool> Diagram::DirectFeedthroughInputs(int output) const {
  get_output_port(output);
  return feedthrough_[output];
}

void Diagram::AppendLeafSystems(std::vector<const LeafSystem*>* leaves) const {
  for (const auto& s : subsystems_) s->AppendLeafSystems(leaves);
}

std::unique_ptr<Context> Diagram::DoAllocateContext(ContextSizes* sizes) const {
  std::unique_ptr<Context> context(NewContext(this));
  const int xc_start = sizes->continuous;
  const int xd_start = sizes->discrete;
  for (int k = 0; k < num_subsystems(); ++k) {
    AdoptSubcontext(context.get(), AllocateContextOf(*subsystems_[k], sizes), k);
  }
  SetContextRanges(context.get(), xc_start, sizes->continuous - xc_start, xd_start, sizes->discrete - xd_start,
                   num_input_ports());
  ResolveInputRoutes(context.get());
  return context;
}

void Diagram::ResolveInputRoutes(Context* context) const {
  for (int k = 0; k < num_subsystems(); ++k) {
    Context& child = *context->children_[k];
    // Only leaf contexts have routes; a nested diagram resolved its own children.
    for (int p = 0; p < static_cast<int>(child.input_routes_.size()); ++p) {
      const InputSource& src = input_sources_[k][p];
      if (!src.from_diagram_input) child.input_routes_[p] = RouteToOutput(src.system, src.port, *context);
    }
  }
}

internal::InputRoute Diagram::RouteToOutput(int system, int port, const Context& context) const {
  const System* s = subsystems_[system].get();
  const Context* c = context.children_[system].get();
  if (const auto* leaf = dynamic_cast<const LeafSystem*>(s)) return {leaf, c, leaf->output_slot(port)};
  const auto* nested = static_cast<const Diagram*>(s);
  const OutputSource& src = nested->output_sources_[port];
  return nested->RouteToOutput(src.system, src.port, *c);
}

void Diagram::DoSetDefaultContext(Context* context) const {
  for (int k = 0; k < num_subsystems(); ++k) {
    SetDefaultContextOf(*subsystems_[k], &context->get_mutable_subcontext(k));
  }
}

void Diagram::DoCalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const {
  const int base = continuous_start(context);
  for (int k : with_continuous_state_) {
    const Context& sub = context.get_subcontext(k);
    subsystems_[k]->CalcTimeDerivatives(sub, derivatives.segment(continuous_start(sub) - base,
                                                                 sub.num_continuous_states()));
  }
}

const Eigen::VectorXd& Diagram::DoEvalVectorOutput(const Context& context, int index) const {
  const OutputSource& src = output_sources_[index];
  return subsystems_[src.system]->EvalVectorOutput(context.get_subcontext(src.system), src.port);
}

const Eigen::VectorXd& Diagram::DoEvalSubsystemInput(const Context& context, int child, int port) const {
  const InputSource& src = input_sources_[child][port];
  if (src.from_diagram_input) return EvalVectorInput(context, src.port);
  return subsystems_[src.system]->EvalVectorOutput(context.get_subcontext(src.system), src.port);
}

namespace {

std::string Anchor(const System& s, const std::string& id, char kind, int port) {
  const bool leaf = dynamic_cast<const LeafSystem*>(&s) != nullptr;
  return id + (leaf ? ":" : "_") + kind + std::to_string(port);
}

std::string Quote(const std::string& text) {
  std::string q;
  for (char c : text) {
    if (c == '"' || c == '\\' || c == '{' || c == '}' || c == '|' || c == '<' || c == '>') q += '\\';
    q += c;
  }
  return q;
}

}  // namespace

void Diagram::DoAppendGraphviz(const std::string& id, std::string* out) const {
  *out += "  subgraph cluster_" + id + " {\n  label=\"" + Quote(get_name()) + "\";\n";
  for (int i = 0; i < num_input_ports(); ++i) {
    *out += "  " + id + "_u" + std::to_string(i) + " [shape=cds, label=\"" + Quote(get_input_port(i).get_name()) + "\"];\n";
  }
  for (int i = 0; i < num_output_ports(); ++i) {
    *out += "  " + id + "_y" + std::to_string(i) + " [shape=cds, label=\"" + Quote(get_output_port(i).get_name()) + "\"];\n";
  }
  for (int k = 0; k < num_subsystems(); ++k) AppendGraphvizOf(*subsystems_[k], id + "_" + std::to_string(k), out);
  for (int k = 0; k < num_subsystems(); ++k) {
    const std::string child_id = id + "_" + std::to_string(k);
    for (int p = 0; p < subsystems_[k]->num_input_ports(); ++p) {
      const InputSource& src = input_sources_[k][p];
      const std::string from = src.from_diagram_input
                                   ? id + "_u" + std::to_string(src.port)
                                   : Anchor(*subsystems_[src.system], id + "_" + std::to_string(src.system), 'y', src.port);
      *out += "  " + from + " -> " + Anchor(*subsystems_[k], child_id, 'u', p) + ";\n";
    }
  }
  for (int i = 0; i < num_output_ports(); ++i) {
    const OutputSource& src = output_sources_[i];
    *out += "  " + Anchor(*subsystems_[src.system], id + "_" + std::to_string(src.system), 'y', src.port) + " -> " +
            id + "_y" + std::to_string(i) + ";\n";
  }
  *out += "  }\n";
}

}  // namespace safedock
