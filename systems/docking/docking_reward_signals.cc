#include "safedock/systems/docking/docking_reward_signals.h"

#include <stdexcept>
#include <vector>

namespace safedock {

namespace {

int CheckedSize(int m) {
  if (m < 1) throw std::invalid_argument("DockingRewardSignals: the size m must be >= 1, got " + std::to_string(m));
  return m;
}

}  // namespace

DockingRewardSignals::DockingRewardSignals(int m, bool funnel_enabled, std::string name)
    : LeafSystem(std::move(name)), m_(CheckedSize(m)), funnel_enabled_(funnel_enabled) {
  const InputPort* e = &DeclareVectorInputPort("e", m_);
  DeclareVectorOutputPort(
      "tracking_reward", 1,
      [e](const Context& c, Eigen::Ref<Eigen::VectorXd> r) { r[0] = (1.0 - e->Eval(c).norm()) / 10.0; },
      OutputDependencies::Inputs({e->get_index()}));
  if (funnel_enabled_) {
    const InputPort* alpha = &DeclareVectorInputPort("alpha", 1);
    const InputPort* u_funnel = &DeclareVectorInputPort("u_funnel", m_);
    const InputPort* u_rl = &DeclareVectorInputPort("u_rl", m_);
    const std::vector<int> inputs = {alpha->get_index(), u_funnel->get_index(), u_rl->get_index()};
    DeclareVectorOutputPort(
        "intervention_rate", 1,
        [alpha, u_funnel, u_rl](const Context& c, Eigen::Ref<Eigen::VectorXd> r) {
          r[0] = alpha->Eval(c)[0] * (u_funnel->Eval(c) - u_rl->Eval(c)).norm();
        },
        OutputDependencies::Inputs(inputs));
    DeclareVectorOutputPort(
        "funnel_input_norm", 1,
        [alpha, u_funnel](const Context& c, Eigen::Ref<Eigen::VectorXd> r) {
          r[0] = (alpha->Eval(c)[0] * u_funnel->Eval(c)).norm();
        },
        OutputDependencies::Inputs({alpha->get_index(), u_funnel->get_index()}));
  } else {
    const auto zero = [](const Context&, Eigen::Ref<Eigen::VectorXd> r) { r[0] = 0.0; };
    DeclareVectorOutputPort("intervention_rate", 1, zero, OutputDependencies::None());
    DeclareVectorOutputPort("funnel_input_norm", 1, zero, OutputDependencies::None());
  }
}

}  // namespace safedock
