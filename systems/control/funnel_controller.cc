#include "safedock/systems/control/funnel_controller.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "safedock/systems/control/funnel_exit.h"
#include "safedock/systems/control/funnel_violation.h"

namespace safedock {

namespace {

int CheckedSize(int m) {
  if (m < 1) throw std::invalid_argument("FunnelController: the output size m must be >= 1, got " + std::to_string(m));
  return m;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

FunnelController::FunnelController(int m, FunnelFunction phi, std::string name)
    : LeafSystem(std::move(name)), m_(CheckedSize(m)), phi_(std::move(phi)) {
  y_ = &DeclareVectorInputPort("y", m_);
  y_dot_ = &DeclareVectorInputPort("y_dot", m_);
  y_ref_ = &DeclareVectorInputPort("y_ref", m_);
  y_ref_dot_ = &DeclareVectorInputPort("y_ref_dot", m_);
  signals_ = DeclareCacheEntry("funnel_signals", 3 * m_ + 2, [this](const Context& c, Eigen::Ref<Eigen::VectorXd> v) {
    CalcSignals(c, v);
  });
  auto slice = [this](int start, int size) {
    return [this, start, size](const Context& c, Eigen::Ref<Eigen::VectorXd> out) {
      out = EvalCacheEntry(c, signals_).segment(start, size);
    };
  };
  DeclareVectorOutputPort("u_funnel", m_, slice(0, m_), OutputDependencies::AllInputs());
  DeclareVectorOutputPort("e", m_, slice(m_, m_), OutputDependencies::AllInputs());
  DeclareVectorOutputPort("e1_norm", 1, slice(3 * m_, 1), OutputDependencies::AllInputs());
  DeclareVectorOutputPort("e2_norm", 1, slice(3 * m_ + 1, 1), OutputDependencies::AllInputs());

  // The guards are computed from the inputs, not from the cache entry: they must
  // stay defined (and not throw) on the far side of the boundary, where the root
  // finder evaluates them.
  DeclareWitnessFunction(
      "funnel_e1", WitnessDirection::kPositiveToNegative,
      [this](const Context& c) { return 1.0 - NormsFromInputs(c).e1_norm; },
      [this](Context* c) { return ExitTermination(*c, NormsFromInputs(*c), false); });
  DeclareWitnessFunction(
      "funnel_e2", WitnessDirection::kPositiveToNegative,
      [this](const Context& c) {
        const ErrorNorms n = NormsFromInputs(c);
        return n.e1_norm < 1.0 ? 1.0 - n.e2_norm : -1.0;
      },
      [this](Context* c) { return ExitTermination(*c, NormsFromInputs(*c), true); });
}

FunnelController::ErrorNorms FunnelController::Compute(double phi, const Eigen::Ref<const Eigen::VectorXd>& e,
                                                       const Eigen::Ref<const Eigen::VectorXd>& e_dot,
                                                       Eigen::Ref<Eigen::VectorXd> u_funnel) {
  ErrorNorms n;
  n.e1_norm = phi * e.norm();
  if (!(n.e1_norm < 1.0)) {
    n.e2_norm = kInf;
    return n;
  }
  // u_funnel holds e2 first.
  u_funnel = phi * e_dot + (phi / (1.0 - n.e1_norm * n.e1_norm)) * e;
  n.e2_norm = u_funnel.norm();
  if (!(n.e2_norm < 1.0)) return n;
  u_funnel *= -1.0 / (1.0 - n.e2_norm * n.e2_norm);
  return n;
}

double FunnelController::CheckedPhi(const Context& context) const {
  const double phi = phi_.phi(context.get_time());
  if (!(phi > 0.0) || !std::isfinite(phi)) {
    std::ostringstream msg;
    msg << "funnel controller '" << GetSystemPathname() << "': the funnel function phi(t) = " << phi
        << " is not positive and finite at t = " << context.get_time();
    throw std::runtime_error(msg.str());
  }
  return phi;
}

FunnelController::ErrorNorms FunnelController::NormsFromInputs(const Context& c) const {
  const double phi = CheckedPhi(c);
  const Eigen::VectorXd& y = y_->Eval(c);
  const Eigen::VectorXd& y_dot = y_dot_->Eval(c);
  const Eigen::VectorXd& y_ref = y_ref_->Eval(c);
  const Eigen::VectorXd& y_ref_dot = y_ref_dot_->Eval(c);
  ErrorNorms n;
  n.e1_norm = phi * (y - y_ref).norm();  // lazy expressions: no temporaries
  if (!(n.e1_norm < 1.0)) {
    n.e2_norm = kInf;
    return n;
  }
  n.e2_norm = (phi * (y_dot - y_ref_dot) + (phi / (1.0 - n.e1_norm * n.e1_norm)) * (y - y_ref)).norm();
  return n;
}

void FunnelController::CalcSignals(const Context& c, Eigen::Ref<Eigen::VectorXd> v) const {
  const double phi = CheckedPhi(c);
  auto e = v.segment(m_, m_);
  auto e_dot = v.segment(2 * m_, m_);
  e = y_->Eval(c) - y_ref_->Eval(c);
  e_dot = y_dot_->Eval(c) - y_ref_dot_->Eval(c);
  const ErrorNorms n = Compute(phi, e, e_dot, v.segment(0, m_));
  if (!n.inside()) ThrowViolation(c, n, n.e1_norm < 1.0);
  v[3 * m_] = n.e1_norm;
  v[3 * m_ + 1] = n.e2_norm;
}

namespace {

// Which error to report for a witness on e2 (`e2` true) or e1: e2 is undefined once
// |e1| >= 1, so e1 then.
bool ReportE2(const FunnelController::ErrorNorms& n, bool e2) { return e2 && n.e1_norm < 1.0; }

}  // namespace

void FunnelController::ThrowViolation(const Context& c, const ErrorNorms& n, bool e2) const {
  if (ReportE2(n, e2)) throw FunnelViolation(GetSystemPathname(), c.get_time(), "e2", n.e2_norm);
  throw FunnelViolation(GetSystemPathname(), c.get_time(), "e1", n.e1_norm);
}

EventStatus FunnelController::ExitTermination(const Context& c, const ErrorNorms& n, bool e2) const {
  if (ReportE2(n, e2)) return FunnelExitTermination(*this, c.get_time(), "e2", n.e2_norm);
  return FunnelExitTermination(*this, c.get_time(), "e1", n.e1_norm);
}

}  // namespace safedock
