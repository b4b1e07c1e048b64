#include "safedock/systems/primitives/constant_vector_source.h"

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("ConstantVectorSource outputs its value, which each context may change") {
  ConstantVectorSource s(Eigen::Vector3d(1, -2, 3), "c");
  auto a = s.CreateDefaultContext();
  auto b = s.CreateDefaultContext();
  CHECK(s.get_output_port(0).Eval(*a) == Eigen::Vector3d(1, -2, 3));
  a->get_mutable_numeric_parameter(s.value_parameter()) = Eigen::Vector3d(4, 5, 6);
  CHECK(s.get_output_port(0).Eval(*a) == Eigen::Vector3d(4, 5, 6));
  CHECK(s.get_output_port(0).Eval(*b) == Eigen::Vector3d(1, -2, 3));
  CHECK(s.num_input_ports() == 0);
}

}  // namespace
}  // namespace safedock
