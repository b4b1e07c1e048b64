#include "safedock/systems/control/funnel_monitor.h"

#include <stdexcept>

#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_violation.h"

namespace safedock {

FunnelMonitor::FunnelMonitor(int m, FunnelFunction phi, std::string name, bool stop_at_exit)
    : LeafSystem(std::move(name)), phi_(std::move(phi)), stop_at_exit_(stop_at_exit), m_(m) {
  if (m < 1) throw std::invalid_argument("FunnelMonitor: output size must be >= 1, got " + std::to_string(m));
  const InputPort& y = DeclareVectorInputPort("y", m);
  const InputPort& y_dot = DeclareVectorInputPort("y_dot", m);
  const InputPort& y_ref = DeclareVectorInputPort("y_ref", m);
  const InputPort& y_ref_dot = DeclareVectorInputPort("y_ref_dot", m);
  // signals = (e, |e1|, |e2|)
  signals_ = DeclareCacheEntry("signals", m + 2, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> s) {
    CalcSignals(c, s);
  });
  DeclareVectorOutputPort(
      "e", m, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> e) { e = EvalCacheEntry(c, signals_).head(m_); },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "e1_norm", 1,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> v) { v[0] = EvalCacheEntry(c, signals_)[m_]; },
      OutputDependencies::AllInputs());
  DeclareVectorOutputPort(
      "e2_norm", 1,
      [this](const Context& c, Eigen::Ref<Eigen::VectorXd> v) { v[0] = EvalCacheEntry(c, signals_)[m_ + 1]; },
      OutputDependencies::AllInputs());
  (void)y_dot;
  (void)y_ref_dot;
  if (!stop_at_exit_) return;
  DeclareWitnessFunction(
      "funnel_e1", WitnessDirection::kPositiveToNegative,
      [this, &y, &y_ref](const Context& c) { return 1.0 - phi_.phi(c.get_time()) * (y.Eval(c) - y_ref.Eval(c)).norm(); },
      [this, &y, &y_ref](Context* c) {
        const double e1 = phi_.phi(c->get_time()) * (y.Eval(*c) - y_ref.Eval(*c)).norm();
        return FunnelExitTermination(*this, c->get_time(), "e1", e1);
      });
}

void FunnelMonitor::CalcSignals(const Context& c, Eigen::Ref<Eigen::VectorXd> s) const {
  const double phi = phi_.phi(c.get_time());
  s.head(m_) = get_input_port(0).Eval(c) - get_input_port(2).Eval(c);
  const double e1 = phi * s.head(m_).norm();
  if (e1 >= 1.0) {
    if (stop_at_exit_) throw FunnelViolation(GetSystemPathname(), c.get_time(), "e1", e1);
    s[m_] = e1;
    s[m_ + 1] = 0.0;  // e2 is defined inside the funnel only
    return;
  }
  // e2 = phi e_dot + e1 / (1 - |e1|^2), with e1 = phi e.
  const double gain = 1.0 / (1.0 - e1 * e1);
  const Eigen::VectorXd& y_dot = get_input_port(1).Eval(c);
  const Eigen::VectorXd& y_ref_dot = get_input_port(3).Eval(c);
  double e2_squared = 0.0;
  for (int i = 0; i < m_; ++i) {
    const double e2_i = phi * (y_dot[i] - y_ref_dot[i]) + gain * phi * s[i];
    e2_squared += e2_i * e2_i;
  }
  s[m_] = e1;
  s[m_ + 1] = std::sqrt(e2_squared);
}

}  // namespace safedock
