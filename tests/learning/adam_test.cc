#include "safedock/learning/nn/adam.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

namespace safedock::nn {
namespace {

TEST_CASE("Adam's first step from m = v = 0 moves each parameter by -lr g / (|g| + eps)") {
  AdamOptions o;
  o.learning_rate = 0.01;
  Adam<double> adam(4, o);
  Eigen::VectorXd p(4), g(4);
  p << 1.0, -2.0, 0.5, 3.0;
  g << 0.3, -4.0, 1e-3, 0.0;
  const Eigen::VectorXd p0 = p;
  const double norm = adam.Step(p, g);
  CHECK(norm == Approx(g.norm()).epsilon(1e-15));
  // m_hat = g and v_hat = g^2 after one step, so the move is lr * g / (|g| + eps),
  // i.e. lr * sign(g) up to eps.
  for (int i = 0; i < 4; ++i) {
    const double expected = -o.learning_rate * g[i] / (std::abs(g[i]) + o.epsilon);
    CHECK(p[i] - p0[i] == Approx(expected).epsilon(1e-12).margin(1e-18));
  }
  CHECK(p[3] == p0[3]);  // zero gradient, no move
  CHECK(adam.step_count() == 1);
  CHECK(adam.first_moment().isApprox(0.1 * g, 1e-15));
  CHECK(adam.second_moment().isApprox(0.001 * g.cwiseProduct(g), 1e-12));
}

TEST_CASE("Adam's second step follows the bias-corrected formula") {
  AdamOptions o;
  o.learning_rate = 0.1;
  Adam<double> adam(1, o);
  Eigen::VectorXd p(1);
  p << 0.0;
  Eigen::VectorXd g1(1), g2(1);
  g1 << 2.0;
  g2 << -1.0;
  adam.Step(p, g1);
  const double p1 = p[0];
  adam.Step(p, g2);
  const double m = 0.9 * (0.1 * 2.0) + 0.1 * -1.0;
  const double v = 0.999 * (0.001 * 4.0) + 0.001 * 1.0;
  const double m_hat = m / (1 - 0.81);
  const double v_hat = v / (1 - 0.999 * 0.999);
  CHECK(p[0] - p1 == Approx(-0.1 * m_hat / (std::sqrt(v_hat) + 1e-8)).epsilon(1e-12));
}

TEST_CASE("Adam minimizes a convex quadratic") {
  // f(p) = 0.5 (p - p*)^T A (p - p*), A symmetric positive definite.
  Eigen::Matrix3d a;
  a << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  const Eigen::Vector3d target(1.0, -2.0, 0.5);
  AdamOptions o;
  o.learning_rate = 0.05;
  Adam<double> adam(3, o);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::VectorXd g = a * (p - target);
    adam.Step(p, g);
  }
  CHECK((p - target).norm() < 1e-4);
}

TEST_CASE("Global-norm clipping scales large gradients to max_norm and leaves small ones alone") {
  // Fixed-size vectors: GCC 12 reports a false -Warray-bounds for Eigen's packet
  // loads on a heap vector of 3 doubles here.
  const Eigen::Vector3d g(3.0, -4.0, 12.0);  // norm 13
  Eigen::Vector3d clipped = g;
  CHECK(Adam<double>::ClipByGlobalNorm(clipped, 2.0) == 13.0);
  CHECK(clipped.norm() == Approx(2.0).epsilon(1e-15));
  CHECK(clipped.isApprox(g * (2.0 / 13.0), 1e-15));
  Eigen::Vector3d small = g;
  CHECK(Adam<double>::ClipByGlobalNorm(small, 20.0) == 13.0);
  CHECK(small == g);
  Eigen::Vector3d off = g;
  Adam<double>::ClipByGlobalNorm(off, 0.0);  // disabled
  CHECK(off == g);

  SECTION("Step clips before the update and reports the pre-clip norm") {
    AdamOptions clip;
    clip.learning_rate = 0.01;
    clip.max_grad_norm = 2.0;
    AdamOptions plain = clip;
    plain.max_grad_norm = 0.0;
    Adam<double> clipping(3, clip), reference(3, plain);
    Eigen::VectorXd p1 = Eigen::VectorXd::Ones(3), p2 = p1;
    const Eigen::Vector3d g_before = g;
    for (int step = 0; step < 3; ++step) {
      CHECK(clipping.Step(p1, g) == 13.0);
      reference.Step(p2, clipped);
    }
    CHECK(g == g_before);  // the caller's gradient is not modified
    CHECK(p1.isApprox(p2, 1e-14));
    CHECK(clipping.first_moment().isApprox(reference.first_moment(), 1e-14));
  }
}

TEST_CASE("Adam checks sizes and options") {
  CHECK_THROWS_AS(Adam<double>(-1), std::invalid_argument);
  AdamOptions bad;
  bad.beta1 = 1.0;
  CHECK_THROWS_AS(Adam<double>(2, bad), std::invalid_argument);
  Adam<double> adam(2);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3);
  CHECK_THROWS_AS(adam.Step(p, p), std::invalid_argument);
  CHECK_THROWS_AS(adam.set_learning_rate(-1.0), std::invalid_argument);
}

TEST_CASE("Adam serialization round trips bitwise and the restored optimizer continues identically") {
  AdamOptions o;
  o.learning_rate = 1.0 / 3.0;
  o.max_grad_norm = 0.7;
  Adam<double> adam(3, o);
  Eigen::VectorXd p(3), g(3);
  p << 0.1, 0.2, 0.3;
  g << 1.0, -0.5, 0.25;
  for (int i = 0; i < 5; ++i) {
    adam.Step(p, g);
    g = 0.7 * g + p;
  }
  std::stringstream ss;
  adam.Write(ss);
  const std::string text = ss.str();
  Adam<double> back = Adam<double>::Read(ss);
  CHECK(back.step_count() == 5);
  CHECK(back.options().learning_rate == o.learning_rate);
  CHECK(back.options().max_grad_norm == o.max_grad_norm);
  CHECK(std::memcmp(back.first_moment().data(), adam.first_moment().data(), 3 * sizeof(double)) == 0);
  CHECK(std::memcmp(back.second_moment().data(), adam.second_moment().data(), 3 * sizeof(double)) == 0);
  Eigen::VectorXd q = p;
  adam.Step(p, g);
  back.Step(q, g);
  CHECK(std::memcmp(p.data(), q.data(), 3 * sizeof(double)) == 0);

  for (std::size_t cut : {std::size_t{5}, text.size() / 2, text.size() - 2}) {
    CAPTURE(cut);
    std::istringstream truncated(text.substr(0, cut));
    CHECK_THROWS_WITH(Adam<double>::Read(truncated), Catch::Contains("Adam::Read: truncated"));
  }
}

// Found by tests/fuzz: a parameter count the stream does not back (up to 2^31 - 1)
// allocated both moments (2 x 16 GB) before any value was read. Under an address-space
// limit of 1 GB above what the process uses, reading must fail on the stream's
// content, not with std::bad_alloc. (AddressSanitizer reserves terabytes of address
// space, so the limit cannot be set there.)
TEST_CASE("Adam::Read allocates only the moments the stream holds") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("not checked under AddressSanitizer");
#else
  std::stringstream ss;
  Adam<double>(3, AdamOptions{}).Write(ss);
  std::string text = ss.str();
  text.replace(text.find("parameters 3"), 12, "parameters 2147483647");
  long pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  rlimit old{};
  REQUIRE(getrlimit(RLIMIT_AS, &old) == 0);
  rlimit limited = old;
  limited.rlim_cur = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{1} << 30);
  REQUIRE(setrlimit(RLIMIT_AS, &limited) == 0);
  std::string what;
  try {
    std::istringstream in(text);
    Adam<double>::Read(in);
  } catch (const std::exception& e) {
    what = e.what();
  }
  REQUIRE(setrlimit(RLIMIT_AS, &old) == 0);
  CHECK_THAT(what, Catch::Contains("Adam::Read: bad first moment 'v'"));
#endif
}

}  // namespace
}  // namespace safedock::nn
