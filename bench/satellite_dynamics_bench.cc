// Micro-benchmarks of the satellite plant's physics (systems/satellite).
// Build: add `safedock_add_benchmark(satellite_dynamics_bench satellite_dynamics_bench.cc)`
// to bench/CMakeLists.txt; run e.g. with --benchmark_repetitions=5.
// Each benchmark cycles through a fixed set of random states so that the
// branch predictor and the trigonometric functions see realistic inputs.

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <random>

#include <Eigen/Cholesky>

#include "safedock/systems/satellite/satellite_dynamics.h"

namespace {

using safedock::Matrix6d;
using safedock::Matrix9d;
using safedock::SatelliteDynamics;
using safedock::Vector9d;

constexpr std::size_t kStates = 64;

struct States {
  std::array<Vector9d, kStates> q, qdot, u;
  States() {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (std::size_t i = 0; i < kStates; ++i) {
      for (int j = 0; j < 9; ++j) {
        q[i](j) = 3.0 * unit(rng);
        qdot[i](j) = unit(rng);
        u[i](j) = 10.0 * unit(rng);
      }
      q[i](3) *= 0.4;  // keep away from the Euler singularity theta = +-pi/2
      q[i](4) *= 0.4;
    }
  }
};

const States& TestStates() {
  static const States states;
  return states;
}

void BM_Acceleration(benchmark::State& state) {
  const SatelliteDynamics dyn;
  const States& s = TestStates();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.Acceleration(s.q[i], s.qdot[i], s.u[i]));
    i = (i + 1) % kStates;
  }
}
BENCHMARK(BM_Acceleration);

void BM_MassMatrix(benchmark::State& state) {
  const SatelliteDynamics dyn;
  const States& s = TestStates();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.MassMatrix(s.q[i]));
    i = (i + 1) % kStates;
  }
}
BENCHMARK(BM_MassMatrix);

void BM_Bias(benchmark::State& state) {
  const SatelliteDynamics dyn;
  const States& s = TestStates();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.Bias(s.q[i], s.qdot[i]));
    i = (i + 1) % kStates;
  }
}
BENCHMARK(BM_Bias);

void BM_InputMatrix(benchmark::State& state) {
  const SatelliteDynamics dyn;
  const States& s = TestStates();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dyn.InputMatrix(s.q[i]));
    i = (i + 1) % kStates;
  }
}
BENCHMARK(BM_InputMatrix);

// The same accelerations through the reference (explicit-Jacobian) path:
// M11^-1 (-k1 + g^T u1..6 - M12 u7..9) from MassMatrix and Bias, for comparison.
void BM_AccelerationFromMassMatrixAndBias(benchmark::State& state) {
  const SatelliteDynamics dyn;
  const States& s = TestStates();
  std::size_t i = 0;
  for (auto _ : state) {
    const Matrix9d m = dyn.MassMatrix(s.q[i]);
    const Vector9d k = dyn.Bias(s.q[i], s.qdot[i]);
    const Matrix6d gt = dyn.InputGain(s.q[i]);
    Vector9d qdd;
    qdd.head<6>() = m.topLeftCorner<6, 6>().llt().solve(
        gt * s.u[i].head<6>() - k.head<6>() - m.topRightCorner<6, 3>() * s.u[i].tail<3>());
    qdd.tail<3>() = s.u[i].tail<3>();
    benchmark::DoNotOptimize(qdd);
    i = (i + 1) % kStates;
  }
}
BENCHMARK(BM_AccelerationFromMassMatrixAndBias);

}  // namespace

// main() comes from benchmark::benchmark_main (see bench/CMakeLists.txt).
