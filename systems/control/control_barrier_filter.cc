#include "safedock/systems/control/control_barrier_filter.h"

#include <cmath>
#include <stdexcept>

namespace safedock {

namespace {

// Per-thread scratch for a(x) and G(x): Filter() is const and shared by threads, and
// must not allocate per call (it is resized once per thread and size).
struct ModelScratch {
  Eigen::VectorXd drift;
  Eigen::MatrixXd input_matrix;
  Eigen::VectorXd direction;
};

ModelScratch& Scratch(int p, int m) {
  thread_local ModelScratch s;
  if (s.drift.size() != p) s.drift.resize(p);
  if (s.input_matrix.rows() != p || s.input_matrix.cols() != m) s.input_matrix.resize(p, m);
  if (s.direction.size() != m) s.direction.resize(m);
  return s;
}

}  // namespace

ControlBarrierFilter::ControlBarrierFilter(std::shared_ptr<const OutputAccelerationModel> model, FunnelFunction phi,
                                           ControlBarrierGains gains, std::string name)
    : model_(std::move(model)), phi_(std::move(phi)), gains_(gains), name_(std::move(name)) {
  if (!model_) throw std::invalid_argument("ControlBarrierFilter: the model is null");
  if (!(gains_.k0 > 0.0) || !(gains_.k1 > 0.0) || !std::isfinite(gains_.k0) || !std::isfinite(gains_.k1)) {
    throw std::invalid_argument("ControlBarrierFilter: the gains k0 = " + std::to_string(gains_.k0) + ", k1 = " +
                                std::to_string(gains_.k1) + " must be positive and finite");
  }
  if (!(gains_.margin >= 0.0 && gains_.margin < 1.0)) {
    throw std::invalid_argument("ControlBarrierFilter: the margin " + std::to_string(gains_.margin) +
                                " must be in [0, 1)");
  }
  phi_.phi_ddot(0.0);  // throws for a custom funnel without its second derivative
}

double ControlBarrierFilter::Barrier(double t, const Eigen::Ref<const Eigen::VectorXd>& e) const {
  const double phi = phi_.phi(t), rho = 1.0 - gains_.margin;
  return rho * rho - phi * phi * e.squaredNorm();
}

double ControlBarrierFilter::Filter(const SafetyFilterInput& in, Eigen::Ref<Eigen::VectorXd> u) const {
  const int p = output_size(), m = input_size();
  ModelScratch& s = Scratch(p, m);
  model_->Calc(in.state, s.drift, s.input_matrix);
  const double t = in.time;
  const double phi = phi_.phi(t), phi_dot = phi_.phi_dot(t), phi_ddot = phi_.phi_ddot(t);
  double e_e = 0.0, e_edot = 0.0, edot_edot = 0.0, e_accel = 0.0;
  for (int i = 0; i < p; ++i) {
    const double e = in.y[i] - in.y_ref[i];
    const double e_dot = in.y_dot[i] - in.y_ref_dot[i];
    e_e += e * e;
    e_edot += e * e_dot;
    edot_edot += e_dot * e_dot;
    e_accel += e * (s.drift[i] - in.y_ref_ddot[i]);
  }
  const double rho = 1.0 - gains_.margin;
  const double h = rho * rho - phi * phi * e_e;
  const double h_dot = -2.0 * phi * phi_dot * e_e - 2.0 * phi * phi * e_edot;
  const double lf2_h = -2.0 * (phi_dot * phi_dot + phi * phi_ddot) * e_e - 8.0 * phi * phi_dot * e_edot -
                       2.0 * phi * phi * (edot_edot + e_accel);
  // A = -2 phi^2 e^T G as a column: direction = G^T e, A = -2 phi^2 direction.
  for (int j = 0; j < m; ++j) {
    double sum = 0.0;
    for (int i = 0; i < p; ++i) sum += s.input_matrix(i, j) * (in.y[i] - in.y_ref[i]);
    s.direction[j] = -2.0 * phi * phi * sum;
  }
  const double b = -(lf2_h + gains_.k1 * h_dot + gains_.k0 * h);
  const double a_u = s.direction.dot(in.u_rl);
  const double a_norm2 = s.direction.squaredNorm();
  u = in.u_rl;
  if (a_u >= b || !(a_norm2 > 0.0)) return 0.0;
  u += ((b - a_u) / a_norm2) * s.direction;
  return 1.0;
}

}  // namespace safedock
