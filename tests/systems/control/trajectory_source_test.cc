#include "safedock/systems/control/trajectory_source.h"

#include <atomic>
#include <cmath>
#include <memory>

#include <catch2/catch.hpp>

#include "safedock/systems/docking/paper_reference.h"

namespace safedock {
namespace {

// y = (sin 2t, t^3) on [0, 10], counting its evaluations.
class CountingTrajectory final : public Trajectory {
 public:
  int size() const override { return 2; }
  double start_time() const override { return 0.0; }
  double end_time() const override { return 10.0; }
  void Evaluate(double t, Eigen::Ref<Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> d,
                Eigen::Ref<Eigen::VectorXd> dd) const override {
    ++calls;
    v << std::sin(2 * t), t * t * t;
    d << 2 * std::cos(2 * t), 3 * t * t;
    dd << -4 * std::sin(2 * t), 6 * t;
  }
  mutable std::atomic<int> calls{0};
};

TEST_CASE("TrajectorySource outputs the trajectory and its derivatives at the context's time, once per time") {
  auto trajectory = std::make_shared<CountingTrajectory>();
  TrajectorySource source(trajectory, "ref");
  REQUIRE(source.num_input_ports() == 0);
  REQUIRE(source.num_output_ports() == 3);
  CHECK(source.get_output_port(0).get_name() == "y_ref");
  CHECK(source.get_output_port(1).get_name() == "y_ref_dot");
  CHECK(source.get_output_port(2).get_name() == "y_ref_ddot");
  for (int k = 0; k < 3; ++k) CHECK(source.get_output_port(k).size() == 2);
  auto context = source.CreateDefaultContext();
  int expected_calls = 0;
  for (double t : {0.0, 0.3, 1.7, 4.25}) {
    context->SetTime(t);
    for (int repeat = 0; repeat < 3; ++repeat) {  // pulled several times: evaluated once
      const Eigen::VectorXd& y = source.get_value_output_port().Eval(*context);
      const Eigen::VectorXd& yd = source.get_first_derivative_output_port().Eval(*context);
      const Eigen::VectorXd& ydd = source.get_second_derivative_output_port().Eval(*context);
      CHECK(y[0] == Approx(std::sin(2 * t)).margin(1e-15));
      CHECK(y[1] == Approx(t * t * t).margin(1e-15));
      CHECK(yd[0] == Approx(2 * std::cos(2 * t)).margin(1e-15));
      CHECK(yd[1] == Approx(3 * t * t).margin(1e-15));
      CHECK(ydd[0] == Approx(-4 * std::sin(2 * t)).margin(1e-15));
      CHECK(ydd[1] == Approx(6 * t).margin(1e-15));
    }
    ++expected_calls;
    CHECK(trajectory->calls == expected_calls);
  }
}

TEST_CASE("TrajectorySource outputs depend on no input and equal the trajectory's Evaluate") {
  auto reference = std::make_shared<PaperReference>();
  TrajectorySource source(reference);
  auto context = source.CreateDefaultContext();
  Eigen::VectorXd v(9), d(9), dd(9);
  for (double t : {5.0, 25.0, 47.0}) {
    context->SetTime(t);
    reference->Evaluate(t, v, d, dd);
    CHECK(source.get_output_port(0).Eval(*context) == v);
    CHECK(source.get_output_port(1).Eval(*context) == d);
    CHECK(source.get_output_port(2).Eval(*context) == dd);
  }
  CHECK_THROWS_WITH(TrajectorySource(nullptr), Catch::Contains("null"));
}

}  // namespace
}  // namespace safedock
