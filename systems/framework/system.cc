#include "safedock/systems/framework/system.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "safedock/systems/framework/leaf_system.h"
#include "safedock/systems/framework/finite_check.h"
#include "safedock/systems/framework/recoverable_evaluation_error.h"

namespace safedock {

namespace {

template <class Port>
std::string PortNames(const std::vector<std::unique_ptr<Port>>& ports) {
  std::string names;
  for (const auto& p : ports) names += (names.empty() ? "'" : ", '") + p->get_name() + "'";
  return names.empty() ? "none" : names;
}

void CheckName(const System& system, const std::string& name, const char* what) {
  if (name.empty()) {
    throw std::invalid_argument("system '" + system.GetSystemPathname() + "': " + what + " needs a non-empty name");
  }
}

}  // namespace

System::System(std::string name) : name_(std::move(name)) {}

System::~System() = default;

void System::set_name(std::string name) {
  if (parent_ != nullptr) {
    throw std::logic_error("system '" + GetSystemPathname() + "' is part of a diagram and can no longer be renamed");
  }
  name_ = std::move(name);
}

std::string System::GetSystemPathname() const {
  const std::string own = name_.empty() ? std::string("(unnamed)") : name_;
  return parent_ == nullptr ? own : parent_->GetSystemPathname() + "/" + own;
}

const InputPort& System::get_input_port(int index) const {
  if (index < 0 || index >= num_input_ports()) {
    throw std::out_of_range("system '" + GetSystemPathname() + "' has no input port " + std::to_string(index) +
                            " (it has " + std::to_string(num_input_ports()) + ")");
  }
  return *inputs_[index];
}

const OutputPort& System::get_output_port(int index) const {
  if (index < 0 || index >= num_output_ports()) {
    throw std::out_of_range("system '" + GetSystemPathname() + "' has no output port " + std::to_string(index) +
                            " (it has " + std::to_string(num_output_ports()) + ")");
  }
  return *outputs_[index];
}

const InputPort& System::GetInputPort(std::string_view name) const {
  for (const auto& p : inputs_) if (p->get_name() == name) return *p;
  throw std::invalid_argument("system '" + GetSystemPathname() + "' has no input port '" + std::string(name) +
                              "'; its input ports are " + PortNames(inputs_));
}

const OutputPort& System::GetOutputPort(std::string_view name) const {
  for (const auto& p : outputs_) if (p->get_name() == name) return *p;
  throw std::invalid_argument("system '" + GetSystemPathname() + "' has no output port '" + std::string(name) +
                              "'; its output ports are " + PortNames(outputs_));
}

bool System::HasInputPort(std::string_view name) const {
  for (const auto& p : inputs_) if (p->get_name() == name) return true;
  return false;
}

bool System::HasOutputPort(std::string_view name) const {
  for (const auto& p : outputs_) if (p->get_name() == name) return true;
  return false;
}

InputPort& System::AddInputPort(std::string name, int size) {
  CheckName(*this, name, "an input port");
  if (size < 0) throw std::invalid_argument("system '" + GetSystemPathname() + "': input port '" + name + "' has negative size");
  if (HasInputPort(name)) throw std::invalid_argument("system '" + GetSystemPathname() + "' already has an input port '" + name + "'");
  inputs_.push_back(std::unique_ptr<InputPort>(new InputPort(this, num_input_ports(), std::move(name), size)));
  return *inputs_.back();
}

OutputPort& System::AddOutputPort(std::string name, int size) {
  CheckName(*this, name, "an output port");
  if (size < 0) throw std::invalid_argument("system '" + GetSystemPathname() + "': output port '" + name + "' has negative size");
  if (HasOutputPort(name)) throw std::invalid_argument("system '" + GetSystemPathname() + "' already has an output port '" + name + "'");
  outputs_.push_back(std::unique_ptr<OutputPort>(new OutputPort(this, num_output_ports(), std::move(name), size)));
  return *outputs_.back();
}

void System::AddStateSizes(int continuous, int discrete) {
  num_continuous_states_ += continuous;
  num_discrete_states_ += discrete;
}

std::unique_ptr<Context> System::CreateDefaultContext() const {
  ContextSizes sizes;
  std::unique_ptr<Context> context = DoAllocateContext(&sizes);
  auto storage = std::make_unique<internal::ContextStorage>();
  storage->continuous_state = Eigen::VectorXd::Zero(sizes.continuous);
  storage->discrete_state = Eigen::VectorXd::Zero(sizes.discrete);
  storage->cache.resize(sizes.cache);
  context->BindStorage(storage.get());
  context->owned_storage_ = std::move(storage);
  SetDefaultContext(context.get());
  return context;
}

void System::SetDefaultContext(Context* context) const {
  ValidateContext(*context);
  DoSetDefaultContext(context);
  context->Invalidate();
}

void System::CalcTimeDerivatives(const Context& context, Eigen::Ref<Eigen::VectorXd> derivatives) const {
  ValidateContext(context);
  if (derivatives.size() != context.num_continuous_states()) {
    throw std::invalid_argument("CalcTimeDerivatives of system '" + GetSystemPathname() + "': got a vector of size " +
                                std::to_string(derivatives.size()) + ", expected " +
                                std::to_string(context.num_continuous_states()));
  }
  if (derivatives.size() == 0) return;
  DoCalcTimeDerivatives(context, derivatives);
  if (!internal::AllFinite(derivatives.data(), derivatives.size())) {
    Eigen::Index i = 0;
    while (std::isfinite(derivatives[i])) ++i;
    std::ostringstream msg;
    msg << "system '" << GetSystemPathname() << "' produced a non-finite time derivative (element " << i
        << " = " << derivatives[i] << ") at t = " << context.get_time();
    throw RecoverableEvaluationError(msg.str());
  }
}

const Eigen::VectorXd& System::EvalVectorInput(const Context& context, int index) const {
  ValidateContext(context);
  if (index < 0 || index >= num_input_ports()) get_input_port(index);  // throws
  if (context.input_read_log_ != nullptr) context.input_read_log_->push_back(index);
  const auto& fixed = context.fixed_inputs_[index];
  if (fixed.has_value()) return *fixed;
  if (index < static_cast<int>(context.input_routes_.size())) {
    const internal::InputRoute& route = context.input_routes_[index];
    if (route.source != nullptr) return route.source->EvalCacheSlot(*route.context, route.slot);
  }
  if (context.parent_ != nullptr) {
    return context.parent_->system_->DoEvalSubsystemInput(*context.parent_, context.index_in_parent_, index);
  }
  throw std::logic_error(get_input_port(index).GetDescription() +
                         " is neither connected nor fixed; connect it in a DiagramBuilder or call FixValue");
}

const Eigen::VectorXd& System::EvalVectorOutput(const Context& context, int index) const {
  ValidateContext(context);
  if (index < 0 || index >= num_output_ports()) get_output_port(index);  // throws
  return DoEvalVectorOutput(context, index);
}

bool System::HasDirectFeedthrough(int input, int output) const {
  get_input_port(input);
  get_output_port(output);
  return DirectFeedthroughInputs(output)[input];
}

std::string System::GetGraphvizString() const {
  std::string out = "digraph safedock {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  DoAppendGraphviz("s", &out);
  out += "}\n";
  return out;
}

void System::AppendLeafContexts(Context* context, std::vector<Context*>* leaf_contexts) {
  if (dynamic_cast<const LeafSystem*>(context->system_) != nullptr) {
    leaf_contexts->push_back(context);
    return;
  }
  for (auto& child : context->children_) AppendLeafContexts(child.get(), leaf_contexts);
}

void System::ThrowWrongContext(const Context& context) const {
  throw std::logic_error("a context of system '" + context.get_system().GetSystemPathname() +
                         "' was passed to system '" + GetSystemPathname() + "'");
}

const Eigen::VectorXd& System::DoEvalSubsystemInput(const Context&, int, int) const {
  throw std::logic_error("system '" + GetSystemPathname() + "' has no subsystems");
}

void System::DoAppendGraphviz(const std::string& id, std::string* out) const {
  *out += "  " + id + " [label=\"" + name_ + "\"];\n";
}

void System::AdoptSubcontext(Context* parent, std::unique_ptr<Context> child, int index) {
  child->parent_ = parent;
  child->index_in_parent_ = index;
  parent->children_.push_back(std::move(child));
}

// Ports.

const Eigen::VectorXd& InputPort::Eval(const Context& context) const {
  return system_->EvalVectorInput(context, index_);
}

void InputPort::FixValue(Context* context, const Eigen::Ref<const Eigen::VectorXd>& value) const {
  system_->ValidateContext(*context);
  context->FixInputPort(index_, value);
}

std::string InputPort::GetDescription() const {
  return "input port '" + name_ + "' of system '" + system_->GetSystemPathname() + "'";
}

const Eigen::VectorXd& OutputPort::Eval(const Context& context) const {
  return system_->EvalVectorOutput(context, index_);
}

std::string OutputPort::GetDescription() const {
  return "output port '" + name_ + "' of system '" + system_->GetSystemPathname() + "'";
}

}  // namespace safedock
