#include "safedock/systems/framework/leaf_system.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "safedock/systems/framework/finite_check.h"
#include "safedock/systems/framework/recoverable_evaluation_error.h"

namespace safedock {

namespace {

// Clears a cache entry's "computing" flag however its calculator exits.
struct ComputingGuard {
  internal::CacheEntry* entry;
  ~ComputingGuard() { entry->computing = false; }
};

}  // namespace

LeafSystem::LeafSystem(std::string name) : System(std::move(name)) {}

LeafSystem::~LeafSystem() = default;

const InputPort& LeafSystem::DeclareVectorInputPort(std::string name, int size) {
  return AddInputPort(std::move(name), size);
}

const OutputPort& LeafSystem::DeclareVectorOutputPort(std::string name, int size, VectorCalc calc,
                                                      OutputDependencies dependencies) {
  if (!calc) throw std::invalid_argument("system '" + GetSystemPathname() + "': output port '" + name + "' needs a calculator");
  for (int p : dependencies.ports()) {
    if (p < 0 || p >= num_input_ports()) {
      throw std::invalid_argument("system '" + GetSystemPathname() + "': output port '" + name +
                                  "' lists input port " + std::to_string(p) + ", which is not declared (yet)");
    }
  }
  const OutputPort& port = AddOutputPort(name, size);
  output_slots_.push_back(static_cast<int>(cache_slots_.size()));
  cache_slots_.push_back({std::move(name), size, std::move(calc)});
  output_dependencies_.push_back(std::move(dependencies));
  return port;
}

int LeafSystem::DeclareCacheEntry(std::string name, int size, VectorCalc calc) {
  if (!calc || size < 0) {
    throw std::invalid_argument("system '" + GetSystemPathname() + "': cache entry '" + name +
                                "' needs a calculator and a size >= 0");
  }
  entry_slots_.push_back(static_cast<int>(cache_slots_.size()));
  cache_slots_.push_back({std::move(name), size, std::move(calc)});
  return static_cast<int>(entry_slots_.size()) - 1;
}

void LeafSystem::DeclareContinuousState(int size) { DeclareContinuousState(Eigen::VectorXd::Zero(size)); }

void LeafSystem::DeclareContinuousState(const Eigen::VectorXd& initial) {
  if (continuous_default_.size() != 0) {
    throw std::logic_error("system '" + GetSystemPathname() + "' declared continuous state twice; declare one vector");
  }
  continuous_default_ = initial;
  AddStateSizes(static_cast<int>(initial.size()), 0);
}

void LeafSystem::DeclareDiscreteState(int size) { DeclareDiscreteState(Eigen::VectorXd::Zero(size)); }

void LeafSystem::DeclareDiscreteState(const Eigen::VectorXd& initial) {
  if (discrete_default_.size() != 0) {
    throw std::logic_error("system '" + GetSystemPathname() + "' declared discrete state twice; declare one vector");
  }
  discrete_default_ = initial;
  AddStateSizes(0, static_cast<int>(initial.size()));
}

int LeafSystem::DeclareNumericParameter(std::string name, const Eigen::VectorXd& default_value) {
  parameter_names_.push_back(std::move(name));
  parameter_defaults_.push_back(default_value);
  return static_cast<int>(parameter_defaults_.size()) - 1;
}

void LeafSystem::ValidateTiming(const System& system, double period, double offset, const char* what) {
  if (!(period > 0.0) || !std::isfinite(period) || !(offset >= 0.0) || !std::isfinite(offset)) {
    std::ostringstream msg;
    msg << "system '" << system.GetSystemPathname() << "': " << what << " needs period > 0 and offset >= 0, got period "
        << period << " and offset " << offset;
    throw std::invalid_argument(msg.str());
  }
}

void LeafSystem::DeclarePeriodicDiscreteUpdateEvent(double period, double offset, DiscreteUpdateHandler handler) {
  ValidateTiming(*this, period, offset, "a periodic discrete update");
  discrete_updates_.push_back({{period, offset}, std::move(handler)});
}

void LeafSystem::DeclarePeriodicUnrestrictedUpdateEvent(double period, double offset,
                                                        UnrestrictedUpdateHandler handler) {
  ValidateTiming(*this, period, offset, "a periodic unrestricted update");
  unrestricted_updates_.push_back({{period, offset}, std::move(handler)});
}

void LeafSystem::DeclarePeriodicPublishEvent(double period, double offset, PublishHandler handler) {
  ValidateTiming(*this, period, offset, "a periodic publish event");
  publish_events_.push_back({false, {period, offset}, std::move(handler)});
}

void LeafSystem::DeclarePerStepPublishEvent(PublishHandler handler) {
  publish_events_.push_back({true, {}, std::move(handler)});
}

void LeafSystem::DeclareWitnessFunction(std::string name, WitnessDirection direction, WitnessGuard guard,
                                        WitnessHandler handler) {
  if (!guard) throw std::invalid_argument("system '" + GetSystemPathname() + "': witness '" + name + "' needs a guard");
  witnesses_.push_back({std::move(name), direction, std::move(guard), std::move(handler)});
}

void LeafSystem::DoCalcTimeDerivatives(const Context&, Eigen::Ref<Eigen::VectorXd>) const {
  throw std::logic_error("system '" + GetSystemPathname() +
                         "' declares continuous state but does not override DoCalcTimeDerivatives");
}

std::unique_ptr<Context> LeafSystem::DoAllocateContext(ContextSizes* sizes) const {
  std::unique_ptr<Context> context(NewContext(this));
  context->xc_start_ = sizes->continuous;
  context->xc_size_ = static_cast<int>(continuous_default_.size());
  sizes->continuous += context->xc_size_;
  context->xd_start_ = sizes->discrete;
  context->xd_size_ = static_cast<int>(discrete_default_.size());
  sizes->discrete += context->xd_size_;
  context->cache_start_ = sizes->cache;
  context->cache_size_ = static_cast<int>(cache_slots_.size());
  sizes->cache += context->cache_size_;
  context->fixed_inputs_.resize(num_input_ports());
  context->input_routes_.resize(num_input_ports());
  context->parameters_ = parameter_defaults_;
  for (const auto& a : abstract_defaults_) context->abstract_state_.push_back(a->Clone());
  for (const auto& s : scratch_defaults_) context->scratch_.push_back(s->Clone());
  return context;
}

void LeafSystem::DoSetDefaultContext(Context* context) const {
  auto& st = storage(*context);
  st.continuous_state.segment(context->xc_start_, context->xc_size_) = continuous_default_;
  st.discrete_state.segment(context->xd_start_, context->xd_size_) = discrete_default_;
  for (int k = 0; k < context->cache_size_; ++k) {
    internal::CacheEntry& e = st.cache[context->cache_start_ + k];
    e.value = Eigen::VectorXd::Zero(cache_slots_[k].size);
    e.epoch = 0;
    e.computing = false;
  }
  context->parameters_ = parameter_defaults_;
  for (size_t k = 0; k < abstract_defaults_.size(); ++k) context->abstract_state_[k] = abstract_defaults_[k]->Clone();
  for (size_t k = 0; k < scratch_defaults_.size(); ++k) context->scratch_[k] = scratch_defaults_[k]->Clone();
}

const Eigen::VectorXd& LeafSystem::ComputeCacheSlot(const Context& context, int slot,
                                                     internal::CacheEntry* entry_ptr) const {
  auto& st = storage(context);
  internal::CacheEntry& entry = *entry_ptr;
  if (entry.computing) {
    throw std::logic_error("algebraic loop at run time: '" + cache_slots_[slot].name + "' of system '" +
                           GetSystemPathname() +
                           "' depends on its own value; declare the output's dependencies explicitly");
  }
  entry.computing = true;
  {
    ComputingGuard guard{&entry};
    cache_slots_[slot].calc(context, entry.value);
  }
  if (!internal::AllFinite(entry.value.data(), entry.value.size())) {
    Eigen::Index i = 0;
    while (std::isfinite(entry.value[i])) ++i;
    std::ostringstream msg;
    msg << "system '" << GetSystemPathname() << "' computed a non-finite value for '" << cache_slots_[slot].name
        << "' (element " << i << " = " << entry.value[i] << ") at t = " << context.get_time();
    throw RecoverableEvaluationError(msg.str());
  }
  entry.epoch = st.epoch;
  return entry.value;
}

const Eigen::VectorXd& LeafSystem::DoEvalVectorOutput(const Context& context, int index) const {
  return EvalCacheSlot(context, output_slots_[index]);
}

const Eigen::VectorXd& LeafSystem::EvalCacheEntry(const Context& context, int index) const {
  ValidateContext(context);
  if (index < 0 || index >= static_cast<int>(entry_slots_.size())) {
    throw std::out_of_range("system '" + GetSystemPathname() + "' has no cache entry " + std::to_string(index));
  }
  return EvalCacheSlot(context, entry_slots_[index]);
}

std::vector<bool> LeafSystem::DirectFeedthroughInputs(int output) const {
  get_output_port(output);
  const int n = num_input_ports();
  std::vector<bool> result(n, false);
  const OutputDependencies& deps = output_dependencies_[output];
  switch (deps.kind()) {
    case OutputDependencies::Kind::kAll:
      result.assign(n, true);
      return result;
    case OutputDependencies::Kind::kListed:
      for (int p : deps.ports()) result[p] = true;
      return result;
    case OutputDependencies::Kind::kInferred:
      break;
  }
  if (n == 0) return result;
  // Probe: run the calculator once on a stand-alone context with zero inputs and
  // record which inputs it reads. If it cannot run there, assume all of them.
  std::unique_ptr<Context> probe = CreateDefaultContext();
  for (int i = 0; i < n; ++i) probe->FixInputPort(i, Eigen::VectorXd::Zero(get_input_port(i).size()));
  std::vector<int> reads;
  probe->input_read_log_ = &reads;
  try {
    Eigen::VectorXd scratch = Eigen::VectorXd::Zero(get_output_port(output).size());
    cache_slots_[output_slots_[output]].calc(*probe, scratch);
  } catch (const std::exception&) {
    result.assign(n, true);
    return result;
  }
  for (int p : reads) result[p] = true;
  return result;
}

void LeafSystem::AppendLeafSystems(std::vector<const LeafSystem*>* leaves) const { leaves->push_back(this); }

void LeafSystem::DoAppendGraphviz(const std::string& id, std::string* out) const {
  std::string inputs, outputs;
  for (int i = 0; i < num_input_ports(); ++i) {
    inputs += (i ? "|" : "") + std::string("<u") + std::to_string(i) + "> " + get_input_port(i).get_name();
  }
  for (int i = 0; i < num_output_ports(); ++i) {
    outputs += (i ? "|" : "") + std::string("<y") + std::to_string(i) + "> " + get_output_port(i).get_name();
  }
  *out += "  " + id + " [shape=record, label=\"{{" + inputs + "}|" + get_name() + "|{" + outputs + "}}\"];\n";
}

}  // namespace safedock
