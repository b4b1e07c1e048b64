#include "safedock/systems/framework/context.h"

#include <stdexcept>

#include "safedock/systems/framework/system.h"

namespace safedock {

namespace {
std::string Where(const Context& c) { return "context of system '" + c.get_system().GetSystemPathname() + "'"; }
}  // namespace

Context::~Context() = default;

void Context::SetTime(double t) {
  storage_->time = t;
  Invalidate();
}

VectorView Context::get_mutable_continuous_state_vector() {
  Invalidate();
  return VectorView(storage_->continuous_state.data() + xc_start_, xc_size_);
}

void Context::SetContinuousState(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != xc_size_) {
    throw std::invalid_argument(Where(*this) + ": SetContinuousState got " + std::to_string(x.size()) +
                                " values, expected " + std::to_string(xc_size_));
  }
  get_mutable_continuous_state_vector() = x;
}

VectorView Context::get_mutable_discrete_state_vector() {
  Invalidate();
  return VectorView(storage_->discrete_state.data() + xd_start_, xd_size_);
}

void Context::SetDiscreteState(const Eigen::Ref<const Eigen::VectorXd>& xd) {
  if (xd.size() != xd_size_) {
    throw std::invalid_argument(Where(*this) + ": SetDiscreteState got " + std::to_string(xd.size()) +
                                " values, expected " + std::to_string(xd_size_));
  }
  get_mutable_discrete_state_vector() = xd;
}

const Eigen::VectorXd& Context::get_numeric_parameter(int index) const {
  if (index < 0 || index >= num_numeric_parameters()) {
    throw std::out_of_range(Where(*this) + ": no numeric parameter " + std::to_string(index));
  }
  return parameters_[index];
}

Eigen::VectorXd& Context::get_mutable_numeric_parameter(int index) {
  const Eigen::VectorXd& p = get_numeric_parameter(index);
  Invalidate();
  return const_cast<Eigen::VectorXd&>(p);
}

AbstractValue& Context::abstract_state_at(int index) {
  return const_cast<AbstractValue&>(static_cast<const Context*>(this)->abstract_state_at(index));
}

const AbstractValue& Context::abstract_state_at(int index) const {
  if (index < 0 || index >= num_abstract_states()) {
    throw std::out_of_range(Where(*this) + ": no abstract state " + std::to_string(index));
  }
  return *abstract_state_[index];
}

AbstractValue& Context::scratch_at(int index) const {
  if (index < 0 || index >= static_cast<int>(scratch_.size())) {
    throw std::out_of_range(Where(*this) + ": no scratch value " + std::to_string(index));
  }
  return *scratch_[index];
}

void Context::FixInputPort(int index, const Eigen::Ref<const Eigen::VectorXd>& value) {
  const InputPort& port = system_->get_input_port(index);
  if (value.size() != port.size()) {
    throw std::invalid_argument("FixValue on " + port.GetDescription() + ": got " +
                                std::to_string(value.size()) + " values, expected " +
                                std::to_string(port.size()));
  }
  fixed_inputs_[index] = value;
  Invalidate();
}

bool Context::has_fixed_input(int index) const {
  return index >= 0 && index < static_cast<int>(fixed_inputs_.size()) && fixed_inputs_[index].has_value();
}

void Context::ThrowNoSubcontext(int i) const {
  throw std::out_of_range(Where(*this) + ": no subcontext " + std::to_string(i));
}

void Context::BindStorage(internal::ContextStorage* storage) {
  storage_ = storage;
  for (auto& child : children_) child->BindStorage(storage);
}

std::unique_ptr<Context> Context::Clone() const {
  if (parent_ != nullptr) {
    throw std::logic_error(Where(*this) + ": Clone() needs a root context, not a subcontext");
  }
  std::unique_ptr<Context> copy = system_->CreateDefaultContext();
  copy->SetTimeStateAndParametersFrom(*this);
  // Scratch values travel with a clone too.
  std::vector<Context*> mine, theirs;
  System::AppendLeafContexts(const_cast<Context*>(this), &mine);
  System::AppendLeafContexts(copy.get(), &theirs);
  for (size_t i = 0; i < mine.size(); ++i) {
    for (size_t k = 0; k < mine[i]->scratch_.size(); ++k) theirs[i]->scratch_[k] = mine[i]->scratch_[k]->Clone();
  }
  return copy;
}

void Context::SetTimeStateAndParametersFrom(const Context& other) {
  if (other.system_ != system_) {
    throw std::logic_error(Where(*this) + ": SetTimeStateAndParametersFrom got a context of system '" +
                           other.get_system().GetSystemPathname() + "'");
  }
  storage_->time = other.storage_->time;
  get_mutable_continuous_state_vector() = other.get_continuous_state_vector();
  get_mutable_discrete_state_vector() = other.get_discrete_state_vector();
  CopyValuesFrom(other);
  Invalidate();
}

void Context::CopyValuesFrom(const Context& other) {
  fixed_inputs_ = other.fixed_inputs_;
  parameters_ = other.parameters_;
  for (size_t k = 0; k < abstract_state_.size(); ++k) abstract_state_[k] = other.abstract_state_[k]->Clone();
  for (size_t i = 0; i < children_.size(); ++i) children_[i]->CopyValuesFrom(*other.children_[i]);
}

}  // namespace safedock
