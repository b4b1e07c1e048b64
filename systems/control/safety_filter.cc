#include "safedock/systems/control/safety_filter.h"

#include <stdexcept>

namespace safedock {

namespace {

int CheckedSize(int m) {
  if (m < 1) throw std::invalid_argument("SafetyFilter: the size m must be >= 1, got " + std::to_string(m));
  return m;
}

}  // namespace

SafetyFilter::SafetyFilter(int m, bool funnel_enabled, std::string name)
    : LeafSystem(std::move(name)), m_(CheckedSize(m)), funnel_enabled_(funnel_enabled) {
  if (funnel_enabled_) {
    const InputPort* alpha = &DeclareVectorInputPort("alpha", 1);
    const InputPort* u_funnel = &DeclareVectorInputPort("u_funnel", m_);
    const InputPort* u_rl = &DeclareVectorInputPort("u_rl", m_);
    DeclareVectorOutputPort(
        "u", m_,
        [alpha, u_funnel, u_rl](const Context& c, Eigen::Ref<Eigen::VectorXd> u) {
          u = alpha->Eval(c)[0] * u_funnel->Eval(c) + u_rl->Eval(c);
        },
        OutputDependencies::AllInputs());
  } else {
    const InputPort* u_rl = &DeclareVectorInputPort("u_rl", m_);
    DeclareVectorOutputPort(
        "u", m_, [u_rl](const Context& c, Eigen::Ref<Eigen::VectorXd> u) { u = u_rl->Eval(c); },
        OutputDependencies::AllInputs());
  }
}

}  // namespace safedock
