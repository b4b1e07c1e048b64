#include "safedock/systems/control/funnel_monitor.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "safedock/systems/control/funnel_violation.h"

namespace safedock {
namespace {

TEST_CASE("FunnelMonitor computes e, |e1| and |e2| as the funnel controller defines them") {
  FunnelMonitor monitor(2, FunnelFunction::Constant(2.0));
  auto c = monitor.CreateDefaultContext();
  monitor.GetInputPort("y").FixValue(c.get(), Eigen::Vector2d(0.1, -0.2));
  monitor.GetInputPort("y_ref").FixValue(c.get(), Eigen::Vector2d(0.0, 0.0));
  monitor.GetInputPort("y_dot").FixValue(c.get(), Eigen::Vector2d(0.3, 0.0));
  monitor.GetInputPort("y_ref_dot").FixValue(c.get(), Eigen::Vector2d(0.1, 0.1));
  const double e1 = 2.0 * std::sqrt(0.1 * 0.1 + 0.2 * 0.2);
  const double g = 1.0 / (1.0 - e1 * e1);
  const Eigen::Vector2d e2(2.0 * 0.2 + g * 0.2, 2.0 * -0.1 + g * -0.4);
  CHECK(monitor.GetOutputPort("e").Eval(*c) == Eigen::Vector2d(0.1, -0.2));
  CHECK(monitor.GetOutputPort("e1_norm").Eval(*c)[0] == Approx(e1).epsilon(1e-14));
  CHECK(monitor.GetOutputPort("e2_norm").Eval(*c)[0] == Approx(e2.norm()).epsilon(1e-14));
  monitor.GetInputPort("y").FixValue(c.get(), Eigen::Vector2d(0.6, 0.0));  // |e1| = 1.2
  CHECK_THROWS_AS(monitor.GetOutputPort("e1_norm").Eval(*c), FunnelViolation);
}

}  // namespace
}  // namespace safedock
