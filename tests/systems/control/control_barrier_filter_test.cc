// ControlBarrierFilter against independent truths: the barrier's second derivative
// from central differences of h along the model's motion, the KKT conditions of the
// one-constraint QP, and forward invariance of the funnel under an adversary.
#include "safedock/systems/control/control_barrier_filter.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

namespace safedock {
namespace {

// y_ddot = a(x) + G(x) u on x = (y, y_dot), p = m = 2: a nonlinear spring-damper
// whose input matrix depends on the state.
class ToyModel final : public OutputAccelerationModel {
 public:
  int state_size() const override { return 4; }
  int output_size() const override { return 2; }
  int input_size() const override { return 2; }
  void Calc(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> a,
            Eigen::Ref<Eigen::MatrixXd> g) const override {
    a[0] = -2.0 * x[0] - 0.3 * x[2] + std::sin(x[1]);
    a[1] = -1.0 * x[1] - 0.1 * x[3] + 0.5 * x[0] * x[0];
    g << 1.0 + 0.1 * x[0] * x[0], 0.3, 0.2, 1.0 - 0.05 * std::cos(x[1]);
  }
};

// y_ref(t) = (0.3 sin t, 0.2 cos 2t) and its derivatives.
Eigen::Vector2d Ref(double t) { return {0.3 * std::sin(t), 0.2 * std::cos(2 * t)}; }
Eigen::Vector2d RefDot(double t) { return {0.3 * std::cos(t), -0.4 * std::sin(2 * t)}; }
Eigen::Vector2d RefDdot(double t) { return {-0.3 * std::sin(t), -0.8 * std::cos(2 * t)}; }

struct Case {
  double t;
  Eigen::VectorXd x, y, y_dot, y_ref, y_ref_dot, y_ref_ddot, u_rl;
  SafetyFilterInput Input() const { return {t, x, y, y_dot, y_ref, y_ref_dot, y_ref_ddot, u_rl}; }
};

Case MakeCase(double t, const Eigen::Vector4d& x, const Eigen::Vector2d& u_rl) {
  Case c;
  c.t = t;
  c.x = x;
  c.y = x.head<2>();
  c.y_dot = x.tail<2>();
  c.y_ref = Ref(t);
  c.y_ref_dot = RefDot(t);
  c.y_ref_ddot = RefDdot(t);
  c.u_rl = u_rl;
  return c;
}

// h(t0 + s) along y(t0 + s) = y + y_dot s + y_ddot s^2 / 2 (which has the true
// trajectory's first two derivatives at s = 0, hence the true h_dot and h_ddot there).
double HAlong(const FunnelFunction& phi, const Case& c, const Eigen::Vector2d& y_ddot, double s) {
  const Eigen::Vector2d y = c.y + c.y_dot * s + 0.5 * y_ddot * s * s;
  const double p = phi.phi(c.t + s);
  const double rho = 0.9;  // 1 - margin
  return rho * rho - p * p * (y - Ref(c.t + s)).squaredNorm();
}

TEST_CASE("ControlBarrierFilter: h_ddot + k1 h_dot + k0 h = 0 where it binds, >= 0 everywhere (central differences)",
          "[cbf]") {
  auto model = std::make_shared<ToyModel>();
  const FunnelFunction phi = FunnelFunction::ExponentiallyShrinking(0.8, 0.3, 0.4);
  const ControlBarrierGains gains{1.5, 2.5, 0.1};
  ControlBarrierFilter filter(model, phi, gains);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int bound = 0, free = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double t = 3.0 * (unit(rng) + 1.0);
    const Eigen::Vector2d e = Eigen::Vector2d(unit(rng), unit(rng)).normalized() * phi.radius(t) * 0.9 *
                              std::abs(unit(rng));
    Eigen::Vector4d x;
    x << Ref(t) + e, RefDot(t) + Eigen::Vector2d(unit(rng), unit(rng));
    const Case c = MakeCase(t, x, 4.0 * Eigen::Vector2d(unit(rng), unit(rng)));
    Eigen::VectorXd u(2);
    const double activity = filter.Filter(c.Input(), u);
    Eigen::VectorXd a(2);
    Eigen::MatrixXd g(2, 2);
    model->Calc(x, a, g);
    const Eigen::Vector2d y_ddot = a + g * u;
    const double d = 1e-4;
    const double h0 = HAlong(phi, c, y_ddot, 0.0), hp = HAlong(phi, c, y_ddot, d), hm = HAlong(phi, c, y_ddot, -d);
    const double h_dot = (hp - hm) / (2 * d), h_ddot = (hp - 2 * h0 + hm) / (d * d);
    CHECK(h0 == Approx(filter.Barrier(t, e)).margin(1e-15));
    const double condition = h_ddot + gains.k1 * h_dot + gains.k0 * h0;
    // The differences' truncation error is d^2 times the fourth derivative of h,
    // ~ phi^2 |y_ddot|^2 (large where the filter bends a large u_rl).
    const double fd_error = 1e-6 * (1.0 + phi.phi(t) * phi.phi(t) * y_ddot.squaredNorm());
    if (activity > 0.0) {
      ++bound;
      CHECK(condition == Approx(0.0).margin(fd_error));
      // KKT of min |u - u_rl|^2 s.t. A u >= b: u - u_rl = lambda A^T, lambda >= 0,
      // with A = -2 phi^2 e^T G.
      const Eigen::Vector2d grad = -2.0 * phi.phi(t) * phi.phi(t) * g.transpose() * e;
      const Eigen::Vector2d step = u - c.u_rl;
      CHECK(std::abs(step.x() * grad.y() - step.y() * grad.x()) <= 1e-9 * (1.0 + step.norm() * grad.norm()));
      CHECK(step.dot(grad) > 0.0);
    } else {
      ++free;
      CHECK(u == c.u_rl);
      CHECK(condition >= -fd_error);
    }
  }
  CHECK(bound > 20);
  CHECK(free > 20);
}

// RK4 on the toy plant with the input recomputed at every stage (continuous feedback).
double MinBarrierUnderAdversary(const ControlBarrierFilter* filter, const FunnelFunction& phi, double* min_h) {
  ToyModel model;
  Eigen::Vector4d x;
  x << Ref(0.0), RefDot(0.0);
  const double h = 1e-3;
  *min_h = 1.0;
  auto f = [&](double t, const Eigen::Vector4d& s) {
    const Eigen::Vector2d e = s.head<2>() - Ref(t);
    // The adversary: push the error outward as hard as the bounds allow.
    const Eigen::Vector2d u_rl = 30.0 * (e.norm() > 1e-9 ? Eigen::Vector2d(e.normalized()) : Eigen::Vector2d(1, 0));
    Eigen::VectorXd u(2);
    if (filter != nullptr) {
      const Case c = MakeCase(t, s, u_rl);
      filter->Filter(c.Input(), u);
    } else {
      u = u_rl;
    }
    Eigen::VectorXd a(2);
    Eigen::MatrixXd g(2, 2);
    model.Calc(s, a, g);
    Eigen::Vector4d dx;
    dx << s.tail<2>(), a + g * u;
    return dx;
  };
  for (int k = 0; k < 8000; ++k) {
    const double t = k * h;
    const Eigen::Vector4d k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                          k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double p = phi.phi(t + h);
    *min_h = std::min(*min_h, 1.0 - p * p * (x.head<2>() - Ref(t + h)).squaredNorm());
  }
  return *min_h;
}

TEST_CASE("ControlBarrierFilter: the error stays in the funnel against an adversary, and without it, it leaves", "[cbf]") {
  const FunnelFunction phi = FunnelFunction::ExponentiallyShrinking(0.8, 0.3, 0.4);
  ControlBarrierFilter filter(std::make_shared<ToyModel>(), phi, ControlBarrierGains{1.0, 2.0, 0.0});
  double guarded = 0.0, unguarded = 0.0;
  MinBarrierUnderAdversary(&filter, phi, &guarded);
  MinBarrierUnderAdversary(nullptr, phi, &unguarded);
  CHECK(guarded >= 0.0);
  CHECK(unguarded < -1.0);
}

TEST_CASE("ControlBarrierFilter: refuses bad gains, a null model, a funnel without phi''", "[cbf]") {
  auto model = std::make_shared<ToyModel>();
  const FunnelFunction phi = FunnelFunction::Constant(2.0);
  CHECK_THROWS_WITH(ControlBarrierFilter(nullptr, phi), Catch::Contains("model is null"));
  CHECK_THROWS_WITH(ControlBarrierFilter(model, phi, {0.0, 1.0}), Catch::Contains("positive"));
  CHECK_THROWS_WITH(ControlBarrierFilter(model, phi, {1.0, 1.0, 1.0}), Catch::Contains("margin"));
  CHECK_THROWS_WITH(ControlBarrierFilter(model, FunnelFunction::Custom([](double) { return 1.0; },
                                                                        [](double) { return 0.0; })),
                    Catch::Contains("no second derivative"));
  CHECK(ControlBarrierFilter(model, phi).name() == "control_barrier_filter");
  CHECK(ControlBarrierFilter(model, phi, {}, "barrier").name() == "barrier");
}

TEST_CASE("FunnelFunction::phi_ddot matches central differences of phi_dot", "[cbf]") {
  const FunnelFunction phi = FunnelFunction::ExponentiallyShrinking(0.8, 0.3, 0.4);
  for (double t : {0.0, 0.7, 3.0, 9.0}) {
    const double d = 1e-5;
    CHECK(phi.phi_ddot(t) == Approx((phi.phi_dot(t + d) - phi.phi_dot(t - d)) / (2 * d)).epsilon(1e-7));
  }
  CHECK(FunnelFunction::Constant(3.0).phi_ddot(1.0) == 0.0);
}

}  // namespace
}  // namespace safedock
