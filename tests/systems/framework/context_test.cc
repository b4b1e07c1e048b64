#include "safedock/systems/framework/context.h"

#include <random>

#include <catch2/catch.hpp>

#include "safedock/systems/framework/leaf_system.h"
#include "tests/support/mass_spring_damper.h"

namespace safedock {
namespace {

struct WithAbstract final : LeafSystem {
  WithAbstract() : LeafSystem("abstract") {
    DeclareDiscreteState(Eigen::Vector3d(1, 2, 3));
    rng_ = DeclareAbstractState(std::mt19937_64(42));
    gain_ = DeclareNumericParameter("gain", Eigen::VectorXd::Constant(1, 2.0));
  }
  int rng_, gain_;
};

TEST_CASE("A context holds defaults and can be changed without touching the system") {
  WithAbstract s;
  auto a = s.CreateDefaultContext();
  CHECK(a->get_time() == 0.0);
  CHECK(a->get_discrete_state_vector() == Eigen::Vector3d(1, 2, 3));
  CHECK(a->get_numeric_parameter(s.gain_)[0] == 2.0);
  a->get_mutable_numeric_parameter(s.gain_)[0] = 5.0;
  a->SetDiscreteState(Eigen::Vector3d(4, 5, 6));
  auto b = s.CreateDefaultContext();
  CHECK(b->get_numeric_parameter(s.gain_)[0] == 2.0);
  CHECK(b->get_discrete_state_vector() == Eigen::Vector3d(1, 2, 3));
  CHECK_THROWS_WITH(a->SetDiscreteState(Eigen::Vector2d(1, 2)), Catch::Contains("expected 3"));
}

TEST_CASE("Clone copies state, parameters and abstract state deeply") {
  WithAbstract s;
  auto a = s.CreateDefaultContext();
  a->SetTime(3.5);
  a->get_mutable_abstract_state<std::mt19937_64>(s.rng_).discard(10);
  auto b = a->Clone();
  CHECK(b->get_time() == 3.5);
  const auto next_a = a->get_mutable_abstract_state<std::mt19937_64>(s.rng_)();
  const auto next_b = b->get_mutable_abstract_state<std::mt19937_64>(s.rng_)();
  CHECK(next_a == next_b);  // same generator state, independent copies
  a->get_mutable_abstract_state<std::mt19937_64>(s.rng_)();
  CHECK(a->get_abstract_state<std::mt19937_64>(s.rng_) != b->get_abstract_state<std::mt19937_64>(s.rng_));
  CHECK_THROWS_WITH(a->get_abstract_state<int>(s.rng_), Catch::Contains("requested a value of type 'int'"));
}

TEST_CASE("A context of one system is refused by another") {
  test::MassSpringDamper a(1, 1, 0.1), b(1, 1, 0.1);
  auto context = a.CreateDefaultContext();
  Eigen::VectorXd xdot(2);
  CHECK_THROWS_WITH(b.CalcTimeDerivatives(*context, xdot), Catch::Contains("was passed to system"));
}

}  // namespace
}  // namespace safedock
