#include "safedock/systems/control/funnel_violation.h"

#include <stdexcept>
#include <type_traits>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("FunnelViolation says who left the funnel, when and by how much") {
  const FunnelViolation v("loop/funnel_controller", 12.3, "e2", 1.00004);
  CHECK(std::string(v.what()) == "funnel controller 'loop/funnel_controller' left the funnel at t = 12.3: |e2| = 1.0000 >= 1");
  CHECK(v.time() == 12.3);
  CHECK(v.which() == "e2");
  CHECK(v.value() == 1.00004);
  const FunnelViolation w("c", 0.5, "e1", 1.25);
  CHECK(std::string(w.what()) == "funnel controller 'c' left the funnel at t = 0.5: |e1| = 1.2500 >= 1");
  CHECK(w.which() == "e1");
  const std::runtime_error& base = w;  // caught as a runtime_error too
  CHECK(std::string(base.what()).find("t = 0.5") != std::string::npos);
  static_assert(std::is_nothrow_copy_constructible_v<FunnelViolation>);
  CHECK_THROWS_AS(FunnelViolation("c", 0.0, "e3", 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace safedock
