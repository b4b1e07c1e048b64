#include "safedock/systems/control/funnel_blend.h"

#include <stdexcept>

namespace safedock {

namespace {

int CheckedSize(int m) {
  if (m < 1) throw std::invalid_argument("FunnelBlend: the size m must be >= 1, got " + std::to_string(m));
  return m;
}

}  // namespace

FunnelBlend::FunnelBlend(int m, std::string name) : LeafSystem(std::move(name)), m_(CheckedSize(m)) {
  const InputPort* alpha = &DeclareVectorInputPort("alpha", 1);
  const InputPort* u_funnel = &DeclareVectorInputPort("u_funnel", m_);
  const InputPort* u_rl = &DeclareVectorInputPort("u_rl", m_);
  DeclareVectorOutputPort(
      "u", m_,
      [alpha, u_funnel, u_rl](const Context& c, Eigen::Ref<Eigen::VectorXd> u) {
        u = alpha->Eval(c)[0] * u_funnel->Eval(c) + u_rl->Eval(c);
      },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "correction", m_,
      [alpha, u_funnel](const Context& c, Eigen::Ref<Eigen::VectorXd> out) {
        out = alpha->Eval(c)[0] * u_funnel->Eval(c);
      },
      OutputDependencies::Inputs({0, 1}));
  DeclareVectorOutputPort(
      "intervention_rate", 1,
      [alpha, u_funnel, u_rl](const Context& c, Eigen::Ref<Eigen::VectorXd> r) {
        r[0] = alpha->Eval(c)[0] * (u_funnel->Eval(c) - u_rl->Eval(c)).norm();
      },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "correction_norm", 1,
      [alpha, u_funnel](const Context& c, Eigen::Ref<Eigen::VectorXd> r) {
        r[0] = (alpha->Eval(c)[0] * u_funnel->Eval(c)).norm();
      },
      OutputDependencies::Inputs({0, 1}));
}

}  // namespace safedock
