#include "safedock/planning/spline_smoother.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "safedock/common/format.h"
#include "safedock/planning/planning_error.h"

namespace safedock {

namespace {

const char* const kJoints[3] = {"theta1", "psi1", "theta2"};

// Point on the polyline `w` at arc length `s` (clamped).
Eigen::Vector3d PathPoint(const std::vector<Eigen::Vector3d>& w, double s) {
  for (size_t i = 0; i + 1 < w.size(); ++i) {
    const double len = (w[i + 1] - w[i]).norm();
    if (s <= len || i + 2 == w.size()) {
      const double f = len > 0.0 ? std::clamp(s / len, 0.0, 1.0) : 0.0;
      return w[i] + f * (w[i + 1] - w[i]);
    }
    s -= len;
  }
  return w.back();
}

// The Hermite data of the joints at the N + 1 knots, in scaled form: P (rad),
// V = h v (rad), A = h^2 a (rad); knots 0 and N are fixed (start, goal, V = A = 0).
struct Layout {
  int segments = 0;
  double h = 0.0;  // piece length [s]
  Eigen::Vector3d start, goal;
  // Index of variable (knot k in 1..N-1, type 0 = P, 1 = V, 2 = A, joint j), or -1 if fixed.
  int Var(int k, int type, int j) const {
    if (k <= 0 || k >= segments) return -1;
    return ((k - 1) * 3 + type) * 3 + j;
  }
  int NumVars() const { return 9 * (segments - 1); }
  // The six Hermite coefficients (P_k, V_k, A_k, A_k+1, V_k+1, P_k+1) of joint j on piece k.
  void Coefficients(const double* x, int k, int j, double c[6]) const {
    const auto get = [&](int kk, int type) {
      const int v = Var(kk, type, j);
      if (v >= 0) return x[v];
      if (type != 0) return 0.0;
      return kk == 0 ? start[j] : goal[j];
    };
    c[0] = get(k, 0);
    c[1] = get(k, 1);
    c[2] = get(k, 2);
    c[3] = get(k + 1, 2);
    c[4] = get(k + 1, 1);
    c[5] = get(k + 1, 0);
  }
  // Variable index of coefficient i of piece k, joint j (-1 if fixed).
  int CoefficientVar(int k, int i, int j) const {
    static constexpr int kKnot[6] = {0, 0, 0, 1, 1, 1};
    static constexpr int kType[6] = {0, 1, 2, 2, 1, 0};
    return Var(k + kKnot[i], kType[i], j);
  }
};

struct Sample {
  int piece;
  double s;  // in [0, 1)
  double t;  // [s]
  double b[6], db[6], ddb[6];
};

class SmootherNlp final : public Ipopt::TNLP {
 public:
  SmootherNlp(const CollisionWorld& world, const SplineSmoother& smoother, const SmootherOptions& o, Layout layout,
              std::vector<double> x0, int samples_per_segment)
      : world_(world), smoother_(smoother), o_(o), layout_(std::move(layout)), x0_(std::move(x0)) {
    for (int k = 0; k < layout_.segments; ++k) {
      for (int i = 0; i < samples_per_segment; ++i) {
        if (k == 0 && i == 0) continue;  // the fixed start
        Sample smp;
        smp.piece = k;
        smp.s = static_cast<double>(i) / samples_per_segment;
        smp.t = (k + smp.s) * layout_.h;
        QuinticSpline::HermiteBasis(smp.s, smp.b, smp.db, smp.ddb);
        samples_.push_back(smp);
      }
    }
    // Gauss-Legendre, 5 points on [0, 1]: exact for the degree-6 integrand.
    const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                          0.2369268850561891};
    for (int q = 0; q < 5; ++q) {
      double b[6], db[6];
      quad_w_[q] = 0.5 * gw[q];
      QuinticSpline::HermiteBasis(0.5 * (gx[q] + 1.0), b, db, quad_ddb_[q]);
    }
    x_ = x0_;
    // The objective's Hessian is constant (a quadratic form): its lower-triangle nonzeros.
    const int n = layout_.NumVars();
    Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
    const double scale = 1.0 / (layout_.h * layout_.h * layout_.h);
    for (int k = 0; k < layout_.segments; ++k) {
      for (int j = 0; j < 3; ++j) {
        for (int a = 0; a < 6; ++a) {
          const int va = layout_.CoefficientVar(k, a, j);
          if (va < 0) continue;
          for (int b = 0; b < 6; ++b) {
            const int vb = layout_.CoefficientVar(k, b, j);
            if (vb < 0) continue;
            double sum = 0.0;
            for (int q = 0; q < 5; ++q) sum += quad_w_[q] * quad_ddb_[q][a] * quad_ddb_[q][b];
            hess(va, vb) += 2.0 * scale * sum;
          }
        }
      }
    }
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c <= r; ++c) {
        if (hess(r, c) != 0.0) hess_entries_.push_back({r, c, hess(r, c)});
      }
    }
  }

  // Hessian of the Lagrangian: the objective's exact (constant) Hessian. The clearance
  // constraints' curvature is left out (a positive semidefinite Gauss-Newton-like
  // approximation); the bound constraints are linear.
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index, const Ipopt::Number*,
              bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    for (size_t e = 0; e < hess_entries_.size(); ++e) {
      if (values) {
        values[e] = obj_factor * hess_entries_[e].value;
      } else {
        iRow[e] = hess_entries_[e].row;
        jCol[e] = hess_entries_[e].col;
      }
    }
    return true;
  }

  // Constraint rows per sample: 3 velocities, 3 accelerations, 1 clearance.
  static constexpr int kRows = 7;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = layout_.NumVars();
    m = kRows * static_cast<int>(samples_.size());
    nnz_jac_g = 0;
    for (const Sample& smp : samples_) nnz_jac_g += 3 * CountVars(smp.piece, -1);  // 2 (v, a) + 1 (clearance) per variable
    nnz_h_lag = static_cast<Ipopt::Index>(hess_entries_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    const Scene& scene = world_.scene();
    const double h = layout_.h;
    for (int k = 1; k < layout_.segments; ++k) {
      for (int j = 0; j < 3; ++j) {
        x_l[layout_.Var(k, 0, j)] = scene.joint_lower[j];
        x_u[layout_.Var(k, 0, j)] = scene.joint_upper[j];
        x_l[layout_.Var(k, 1, j)] = -h * o_.max_velocity * o_.bound_fraction;
        x_u[layout_.Var(k, 1, j)] = h * o_.max_velocity * o_.bound_fraction;
        x_l[layout_.Var(k, 2, j)] = -h * h * o_.max_acceleration * o_.bound_fraction;
        x_u[layout_.Var(k, 2, j)] = h * h * o_.max_acceleration * o_.bound_fraction;
      }
    }
    (void)n;
    for (Ipopt::Index r = 0; r < m; ++r) {
      const int row = r % kRows;
      if (row < 3) {
        g_l[r] = -o_.max_velocity * o_.bound_fraction;
        g_u[r] = o_.max_velocity * o_.bound_fraction;
      } else if (row < 6) {
        g_l[r] = -o_.max_acceleration * o_.bound_fraction;
        g_u[r] = o_.max_acceleration * o_.bound_fraction;
      } else {
        g_l[r] = o_.sample_cushion;
        g_u[r] = 2e19;
      }
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    std::copy(x0_.begin(), x0_.begin() + n, x);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj) override {
    obj = Objective(x, nullptr);
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    Objective(x, grad);
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    for (size_t i = 0; i < samples_.size(); ++i) {
      const Sample& smp = samples_[i];
      Eigen::Vector3d q, v, a;
      Evaluate(x, smp, &q, &v, &a);
      double* row = g + kRows * i;
      for (int j = 0; j < 3; ++j) {
        row[j] = v[j];
        row[3 + j] = a[j];
      }
      row[6] = SoftSlack(q, smp.t);
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    int e = 0;
    const double h = layout_.h;
    for (size_t i = 0; i < samples_.size(); ++i) {
      const Sample& smp = samples_[i];
      const int r0 = kRows * static_cast<int>(i);
      Eigen::Vector3d grad_q = Eigen::Vector3d::Zero();
      if (values) {
        Eigen::Vector3d q, v, a;
        Evaluate(x, smp, &q, &v, &a);
        SoftSlack(q, smp.t, &grad_q);
      }
      for (int j = 0; j < 3; ++j) {  // velocity and acceleration of joint j
        for (int c = 0; c < 6; ++c) {
          const int var = layout_.CoefficientVar(smp.piece, c, j);
          if (var < 0) continue;
          if (values) {
            values[e] = smp.db[c] / h;
            values[e + 1] = smp.ddb[c] / (h * h);
          } else {
            iRow[e] = r0 + j;
            jCol[e] = var;
            iRow[e + 1] = r0 + 3 + j;
            jCol[e + 1] = var;
          }
          e += 2;
        }
      }
      for (int j = 0; j < 3; ++j) {  // clearance
        for (int c = 0; c < 6; ++c) {
          const int var = layout_.CoefficientVar(smp.piece, c, j);
          if (var < 0) continue;
          if (values) {
            values[e] = grad_q[j] * smp.b[c];
          } else {
            iRow[e] = r0 + 6;
            jCol[e] = var;
          }
          ++e;
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                         Ipopt::Number obj, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    objective_ = obj;
  }

  const std::vector<double>& solution() const { return x_; }
  double ObjectiveAt(const double* x) const { return Objective(x, nullptr); }

  void Evaluate(const double* x, const Sample& smp, Eigen::Vector3d* q, Eigen::Vector3d* v, Eigen::Vector3d* a) const {
    const double h = layout_.h;
    for (int j = 0; j < 3; ++j) {
      double c[6];
      layout_.Coefficients(x, smp.piece, j, c);
      double p = 0, d = 0, dd = 0;
      for (int i = 0; i < 6; ++i) {
        p += smp.b[i] * c[i];
        d += smp.db[i] * c[i];
        dd += smp.ddb[i] * c[i];
      }
      (*q)[j] = p;
      (*v)[j] = d / h;
      (*a)[j] = dd / (h * h);
    }
  }

 private:
  // A smooth lower bound of min_p (distance_p - margin_p): -tau log sum_p exp(-(d_p - m_p) / tau)
  // (never above the minimum, at most tau log(#pairs) below it) [m].
  // With `gradient`: also its gradient in q2 [m/rad], analytic (CollisionWorld::DistanceGradients)
  // or, if SmootherOptions::analytic_gradient is false, by central differences.
  double SoftSlack(const Eigen::Vector3d& q, double t, Eigen::Vector3d* gradient = nullptr) const {
    const double tau = o_.softmin_scale;
    if (gradient && o_.analytic_gradient) {
      world_.DistanceGradients(q, &distances_, &gradients_);
    } else {
      world_.Distances(q, &distances_);
    }
    const Eigen::ArrayXd s = (distances_ - smoother_.MarginsAt(t)).array();
    const double m = s.minCoeff();
    const Eigen::ArrayXd w = (-(s - m) / tau).exp();
    const double value = m - tau * std::log(w.sum());
    if (gradient) {
      if (o_.analytic_gradient) {
        *gradient = gradients_.transpose() * (w / w.sum()).matrix();
      } else {
        for (int j = 0; j < 3; ++j) {
          Eigen::Vector3d qp = q, qm = q;
          qp[j] += o_.fd_step;
          qm[j] -= o_.fd_step;
          (*gradient)[j] = (SoftSlack(qp, t) - SoftSlack(qm, t)) / (2.0 * o_.fd_step);
        }
      }
    }
    return value;
  }

  // Number of free variables among the coefficients of piece k for one joint (joint < 0: all three joints).
  int CountVars(int k, int joint) const {
    int n = 0;
    for (int j = 0; j < 3; ++j) {
      for (int c = 0; c < 6; ++c) n += layout_.CoefficientVar(k, c, j) >= 0;
    }
    return joint < 0 ? n : n / 3;
  }

  // Integral of |q2_ddot|^2 dt; adds the gradient to `grad` if not null.
  double Objective(const double* x, double* grad) const {
    const double h = layout_.h;
    const double scale = 1.0 / (h * h * h);  // dt = h ds, q_ddot = (sum ddb c) / h^2
    double f = 0.0;
    for (int k = 0; k < layout_.segments; ++k) {
      for (int j = 0; j < 3; ++j) {
        double c[6];
        layout_.Coefficients(x, k, j, c);
        for (int q = 0; q < 5; ++q) {
          double acc = 0.0;
          for (int i = 0; i < 6; ++i) acc += quad_ddb_[q][i] * c[i];
          f += scale * quad_w_[q] * acc * acc;
          if (grad) {
            for (int i = 0; i < 6; ++i) {
              const int var = layout_.CoefficientVar(k, i, j);
              if (var >= 0) grad[var] += 2.0 * scale * quad_w_[q] * acc * quad_ddb_[q][i];
            }
          }
        }
      }
    }
    return f;
  }

  const CollisionWorld& world_;
  const SplineSmoother& smoother_;  // its margins at time t
  const SmootherOptions& o_;
  Layout layout_;
  std::vector<double> x0_;
  std::vector<Sample> samples_;
  double quad_w_[5];
  double quad_ddb_[5][6];
  std::vector<double> x_;
  double objective_ = 0.0;
  struct HessianEntry {
    int row, col;
    double value;
  };
  std::vector<HessianEntry> hess_entries_;
  mutable Eigen::VectorXd distances_;
  mutable Eigen::MatrixXd gradients_;
};

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "status " + std::to_string(static_cast<int>(s));
}

// The spline of the (scaled) solution, in R^9 with the body at the scene's pose.
std::shared_ptr<const QuinticSpline> MakeSpline(const Layout& layout, const std::vector<double>& x,
                                                const Eigen::Matrix<double, 6, 1>& body) {
  const int n = layout.segments + 1;
  std::vector<double> knots(n);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n, 9), d = Eigen::MatrixXd::Zero(n, 9), dd = Eigen::MatrixXd::Zero(n, 9);
  for (int k = 0; k < n; ++k) {
    knots[k] = k * layout.h;
    v.row(k).head<6>() = body.transpose();
    for (int j = 0; j < 3; ++j) {
      const int p = layout.Var(k, 0, j);
      v(k, 6 + j) = p >= 0 ? x[p] : (k == 0 ? layout.start[j] : layout.goal[j]);
      const int vv = layout.Var(k, 1, j), aa = layout.Var(k, 2, j);
      d(k, 6 + j) = vv >= 0 ? x[vv] / layout.h : 0.0;
      dd(k, 6 + j) = aa >= 0 ? x[aa] / (layout.h * layout.h) : 0.0;
    }
  }
  knots.back() = layout.segments * layout.h;
  return std::make_shared<const QuinticSpline>(std::move(knots), std::move(v), std::move(d), std::move(dd));
}

struct DenseCheck {
  double min_slack = std::numeric_limits<double>::infinity();
  double slack_time = 0.0;
  int slack_pair = 0;
  double slack_margin = 0.0;  // that pair's margin at slack_time [m]
  double max_velocity = 0.0, velocity_time = 0.0;
  int velocity_joint = 0;
  double max_acceleration = 0.0, acceleration_time = 0.0;
  int acceleration_joint = 0;
};

DenseCheck Check(const CollisionWorld& world, const SplineSmoother& smoother, const QuinticSpline& spline, double dt) {
  DenseCheck c;
  Eigen::VectorXd y(9), yd(9), ydd(9);
  const int n = static_cast<int>(std::ceil(spline.end_time() / dt));
  for (int i = 0; i <= n; ++i) {
    const double t = std::min(spline.end_time(), i * dt);
    spline.Evaluate(t, y, yd, ydd);
    int pair = 0;
    const Eigen::VectorXd margins = smoother.MarginsAt(t);
    const double slack = world.MinSlack(y.tail<3>(), margins, &pair);
    if (slack < c.min_slack) {
      c.min_slack = slack;
      c.slack_time = t;
      c.slack_pair = pair;
      c.slack_margin = margins[pair];
    }
    for (int j = 0; j < 3; ++j) {
      if (std::abs(yd[6 + j]) > c.max_velocity) {
        c.max_velocity = std::abs(yd[6 + j]);
        c.velocity_time = t;
        c.velocity_joint = j;
      }
      if (std::abs(ydd[6 + j]) > c.max_acceleration) {
        c.max_acceleration = std::abs(ydd[6 + j]);
        c.acceleration_time = t;
        c.acceleration_joint = j;
      }
    }
  }
  return c;
}

// The most violated requirement of a dense check, or "" if none is.
std::string Violation(const CollisionWorld& world, const SmootherOptions& o, const DenseCheck& c) {
  std::vector<std::pair<double, std::string>> v;
  if (c.min_slack < 0.0) {
    v.push_back({-c.min_slack / std::max(1e-9, c.slack_margin),
                 "clearance of " + world.pairs()[c.slack_pair].name + " at t = " + FormatForMessage(c.slack_time) + " s: distance " +
                     FormatForMessage(c.min_slack + c.slack_margin) + " m < margin " + FormatForMessage(c.slack_margin) + " m"});
  }
  if (c.max_velocity > o.max_velocity) {
    v.push_back({c.max_velocity / o.max_velocity - 1.0, "velocity of " + std::string(kJoints[c.velocity_joint]) +
                                                            " at t = " + FormatForMessage(c.velocity_time) + " s: " +
                                                            FormatForMessage(c.max_velocity) + " rad/s > bound " +
                                                            FormatForMessage(o.max_velocity) + " rad/s"});
  }
  if (c.max_acceleration > o.max_acceleration) {
    v.push_back({c.max_acceleration / o.max_acceleration - 1.0,
                 "acceleration of " + std::string(kJoints[c.acceleration_joint]) + " at t = " +
                     FormatForMessage(c.acceleration_time) + " s: " + FormatForMessage(c.max_acceleration) + " rad/s^2 > bound " +
                     FormatForMessage(o.max_acceleration) + " rad/s^2"});
  }
  if (v.empty()) return "";
  return std::max_element(v.begin(), v.end())->second;
}

}  // namespace

SplineSmoother::SplineSmoother(const CollisionWorld& world, SmootherOptions options)
    : world_(world), options_(std::move(options)) {
  const SmootherOptions& o = options_;
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string("smoother ") + name + " = " + FormatForMessage(v) + " must be > 0");
  };
  positive(o.duration, "duration");
  positive(o.max_velocity, "max_velocity");
  positive(o.max_acceleration, "max_acceleration");
  positive(o.fd_step, "fd_step");
  positive(o.check_dt, "check_dt");
  if (o.segments < 0 || o.segments == 1) throw std::invalid_argument("smoother segments = " + std::to_string(o.segments) + " must be 0 (auto) or >= 2");
  if (o.samples_per_segment < 1) throw std::invalid_argument("smoother samples_per_segment must be >= 1");
  if (!(o.bound_fraction > 0.0 && o.bound_fraction <= 1.0)) throw std::invalid_argument("smoother bound_fraction must be in (0, 1]");
  const auto pairs = static_cast<Eigen::Index>(world_.pairs().size());
  if (o.margins.size() == 0) margins_ = Eigen::VectorXd::Constant(pairs, o.clearance_margin);
  else if (o.margins.size() != pairs) {
    throw std::invalid_argument("smoother margins: " + std::to_string(o.margins.size()) + " values for " +
                                std::to_string(pairs) + " pairs");
  } else {
    margins_ = o.margins;
  }
  if (o.tube_radius && o.tube_gains.size() != pairs) {
    throw std::invalid_argument("smoother tube_gains: " + std::to_string(o.tube_gains.size()) + " values for " +
                                std::to_string(pairs) + " pairs");
  }
  if (o.tube_radius && !o.tube_gains.allFinite()) throw std::invalid_argument("smoother tube_gains must be finite");
}

Eigen::VectorXd SplineSmoother::MarginsAt(double t) const {
  if (!options_.tube_radius) return margins_;
  const double r = options_.tube_radius(t);
  if (!(r >= 0.0) || !std::isfinite(r)) {
    throw std::invalid_argument("smoother tube_radius(" + FormatForMessage(t) + ") = " + FormatForMessage(r) +
                                ", expected 0 <= radius < inf");
  }
  return margins_ + options_.tube_gains * r;
}

namespace {

// The initial guess: the path under the minimum-jerk time law
// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, velocities clipped to 0.9 of the bound.
std::vector<double> MinimumJerkGuess(const PlannedPath& path, double length, const Layout& layout,
                                     const SmootherOptions& o) {
  std::vector<double> x(static_cast<size_t>(layout.NumVars()));
  for (int k = 1; k < layout.segments; ++k) {
    const double tau = static_cast<double>(k) / layout.segments;
    const double s = ((6.0 * tau - 15.0) * tau + 10.0) * tau * tau * tau;
    const double ds = 30.0 * tau * tau * (tau - 1.0) * (tau - 1.0) / o.duration;  // ds/dt
    const Eigen::Vector3d q = PathPoint(path.waypoints, s * length);
    const double eps = 1e-4;
    const Eigen::Vector3d dir = (PathPoint(path.waypoints, std::min(length, s * length + eps)) -
                                 PathPoint(path.waypoints, std::max(0.0, s * length - eps))) / (2.0 * eps);
    for (int j = 0; j < 3; ++j) {
      x[layout.Var(k, 0, j)] = q[j];
      const double v = std::clamp(dir[j] * length * ds, -o.max_velocity * 0.9, o.max_velocity * 0.9);
      x[layout.Var(k, 1, j)] = layout.h * v;
      x[layout.Var(k, 2, j)] = 0.0;
    }
  }
  return x;
}

// An Ipopt application with the smoother's options.
Ipopt::SmartPtr<Ipopt::IpoptApplication> SmootherIpopt(const SmootherOptions& o) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", o.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-7);
  app->Options()->SetNumericValue("acceptable_tol", 1e-4);
  app->Options()->SetIntegerValue("acceptable_iter", 5);
  return app;
}

}  // namespace

SmoothingResult SplineSmoother::Smooth(const PlannedPath& path) const {
  const auto t_begin = std::chrono::steady_clock::now();
  if (path.waypoints.size() < 2) throw std::invalid_argument("SplineSmoother::Smooth: the path needs 2 waypoints");
  const SmootherOptions& o = options_;
  double length = 0.0;
  for (size_t i = 0; i + 1 < path.waypoints.size(); ++i) length += (path.waypoints[i + 1] - path.waypoints[i]).norm();
  Layout layout;
  layout.segments = o.segments > 0 ? o.segments : std::clamp(static_cast<int>(std::ceil(length / 0.2)), 6, 24);
  layout.h = o.duration / layout.segments;
  layout.start = path.waypoints.front();
  layout.goal = path.waypoints.back();

  std::vector<double> x = MinimumJerkGuess(path, length, layout, o);

  SmoothingResult result;
  int samples = o.samples_per_segment;
  for (int attempt = 0;; ++attempt) {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = SmootherIpopt(o);
    Ipopt::ApplicationReturnStatus status = app->Initialize();
    if (status != Ipopt::Solve_Succeeded) {
      throw PlanningError(PlanningError::Kind::kSmoothingFailed, "Ipopt failed to initialise: " + StatusName(status));
    }
    auto* raw = new SmootherNlp(world_, *this, o, layout, x, samples);
    // The objective scaled to about 1 at the initial guess.
    const double f0 = raw->ObjectiveAt(x.data());
    app->Options()->SetNumericValue("obj_scaling_factor", f0 > 1e-300 ? 1.0 / f0 : 1.0);
    Ipopt::SmartPtr<Ipopt::TNLP> nlp = raw;
    status = app->OptimizeTNLP(nlp);
    result.status = StatusName(status);
    if (Ipopt::IsValid(app->Statistics())) result.iterations += app->Statistics()->IterationCount();
    x = raw->solution();
    auto spline = MakeSpline(layout, x, world_.scene().body_pose);
    const DenseCheck check = Check(world_, *this, *spline, o.check_dt);
    const std::string violation = Violation(world_, o, check);
    const bool converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
    if (converged && violation.empty()) {
      result.spline = spline;
      result.objective = raw->ObjectiveAt(x.data());
      result.samples_per_segment = samples;
      result.refinements = attempt;
      result.dense_min_slack = check.min_slack;
      result.dense_max_velocity = check.max_velocity;
      result.dense_max_acceleration = check.max_acceleration;
      break;
    }
    if (!converged || attempt >= o.refinements) {
      throw PlanningError(PlanningError::Kind::kSmoothingFailed,
                          "smoothing failed over " + FormatForMessage(o.duration) + " s (Ipopt: " + result.status + ", " +
                              std::to_string(layout.segments) + " pieces, " + std::to_string(samples) +
                              " samples per piece): " +
                              (violation.empty() ? std::string("no constraint is violated at the final iterate")
                                                 : "most violated constraint: " + violation));
    }
    samples *= 2;  // the optimum met the constraints at the samples only: sample more densely, warm-started
  }
  result.solve_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_begin).count();
  return result;
}

}  // namespace safedock
