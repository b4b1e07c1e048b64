#include "safedock/systems/control/tracking_error.h"

#include <stdexcept>

namespace safedock {

namespace {

int CheckedSize(int m) {
  if (m < 1) throw std::invalid_argument("TrackingError: the size m must be >= 1, got " + std::to_string(m));
  return m;
}

}  // namespace

TrackingError::TrackingError(int m, std::string name) : LeafSystem(std::move(name)), m_(CheckedSize(m)) {
  const InputPort* y = &DeclareVectorInputPort("y", m_);
  const InputPort* y_dot = &DeclareVectorInputPort("y_dot", m_);
  const InputPort* y_ref = &DeclareVectorInputPort("y_ref", m_);
  const InputPort* y_ref_dot = &DeclareVectorInputPort("y_ref_dot", m_);
  DeclareVectorOutputPort(
      "e", m_, [y, y_ref](const Context& c, Eigen::Ref<Eigen::VectorXd> e) { e = y->Eval(c) - y_ref->Eval(c); },
      OutputDependencies::Inputs({y->get_index(), y_ref->get_index()}));
  DeclareVectorOutputPort(
      "e_dot", m_,
      [y_dot, y_ref_dot](const Context& c, Eigen::Ref<Eigen::VectorXd> e_dot) {
        e_dot = y_dot->Eval(c) - y_ref_dot->Eval(c);
      },
      OutputDependencies::Inputs({y_dot->get_index(), y_ref_dot->get_index()}));
}

}  // namespace safedock
