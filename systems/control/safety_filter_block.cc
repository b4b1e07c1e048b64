#include "safedock/systems/control/safety_filter_block.h"

#include <stdexcept>

namespace safedock {

namespace {

const std::shared_ptr<const SafetyFilter>& Checked(const std::shared_ptr<const SafetyFilter>& filter) {
  if (!filter) throw std::invalid_argument("SafetyFilterBlock: the filter is null");
  if (filter->state_size() < 1 || filter->output_size() < 1 || filter->input_size() < 1) {
    throw std::invalid_argument("SafetyFilterBlock: filter '" + filter->name() + "' has a size below 1");
  }
  return filter;
}

}  // namespace

SafetyFilterBlock::SafetyFilterBlock(std::shared_ptr<const SafetyFilter> filter, std::string name)
    : LeafSystem(std::move(name)), filter_(Checked(filter)), m_(filter_->input_size()) {
  const int n = filter_->state_size(), p = filter_->output_size();
  DeclareVectorInputPort("state", n);
  for (const char* port : {"y", "y_dot", "y_ref", "y_ref_dot", "y_ref_ddot"}) DeclareVectorInputPort(port, p);
  DeclareVectorInputPort("u_rl", m_);
  filtered_ = DeclareCacheEntry("filtered", m_ + 1, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> out) {
    CalcFiltered(c, out);
  });
  DeclareVectorOutputPort(
      "u", m_, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> u) { u = EvalCacheEntry(c, filtered_).head(m_); },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "correction", m_,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> out) {
        out = EvalCacheEntry(c, filtered_).head(m_) - get_input_port(6).Eval(c);
      },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "activity", 1, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> out) { out[0] = EvalCacheEntry(c, filtered_)[m_]; },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "intervention_rate", 1,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> out) {
        out[0] = (EvalCacheEntry(c, filtered_).head(m_) - get_input_port(6).Eval(c)).norm();
      },
      OutputDependencies::AllInputs());
}

void SafetyFilterBlock::CalcFiltered(const Context& c, Eigen::Ref<Eigen::VectorXd> out) const {
  const SafetyFilterInput input{c.get_time(),
                                get_input_port(0).Eval(c),
                                get_input_port(1).Eval(c),
                                get_input_port(2).Eval(c),
                                get_input_port(3).Eval(c),
                                get_input_port(4).Eval(c),
                                get_input_port(5).Eval(c),
                                get_input_port(6).Eval(c)};
  out[m_] = filter_->Filter(input, out.head(m_));
}

}  // namespace safedock
