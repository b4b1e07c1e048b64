// The dense kernels of every instruction set this CPU runs, against plain loops in
// double (an independent evaluation), with float tolerances from the standard
// rounding-error bound; and their results independent of where the data lies.
#include "safedock/learning/nn/dense_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

namespace safedock::nn {
namespace {

template <typename T>
std::vector<T> Random(std::size_t n, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<T> v(n);
  for (T& x : v) x = static_cast<T>(u(rng));
  return v;
}

// Entry (i, j) of op(M) for a column-major M with leading dimension ld.
template <typename T>
double At(const std::vector<T>& m, int ld, bool transpose, int i, int j) {
  return transpose ? double(m[static_cast<std::size_t>(i) * ld + j]) : double(m[static_cast<std::size_t>(j) * ld + i]);
}

// Checks C = op(A) op(B) + beta C0 entry by entry against a double loop, within
// the bound |error| <= 2 k u sum_l |a_il b_lj| + u |c| (u the unit roundoff of T).
template <typename T>
void CheckGemm(const DenseKernels& kernels, bool ta, bool tb, int m, int n, int k, T beta, std::mt19937_64& rng) {
  CAPTURE(kernels.name, sizeof(T), ta, tb, m, n, k, double(beta));
  const int lda = (ta ? k : m) + 3, ldb = (tb ? n : k) + 2, ldc = m + 5;
  const auto a = Random<T>(static_cast<std::size_t>(lda) * (ta ? m : k), rng);
  const auto b = Random<T>(static_cast<std::size_t>(ldb) * (tb ? k : n), rng);
  const auto c0 = Random<T>(static_cast<std::size_t>(ldc) * n, rng);
  auto c = c0;
  kernels.For<T>().gemm(ta, tb, m, n, k, a.data(), lda, b.data(), ldb, beta, c.data(), ldc);
  const double u = std::numeric_limits<T>::epsilon() / 2;
  double worst = 0.0;  // error / bound
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      double exact = beta != T(0) ? double(c0[static_cast<std::size_t>(j) * ldc + i]) : 0.0;
      double magnitude = std::abs(exact);
      for (int l = 0; l < k; ++l) {
        const double p = At(a, lda, ta, i, l) * At(b, ldb, tb, l, j);
        exact += p;
        magnitude += std::abs(p);
      }
      const double got = c[static_cast<std::size_t>(j) * ldc + i];
      const double bound = 2.0 * (k + 1) * u * magnitude + u * std::abs(exact) + 1e-300;
      worst = std::max(worst, std::abs(got - exact) / bound);
    }
  }
  CHECK(worst <= 1.0);
  // The padding between columns is never written.
  for (int j = 0; j < n; ++j) {
    for (int i = m; i < ldc; ++i) {
      CHECK(c[static_cast<std::size_t>(j) * ldc + i] == c0[static_cast<std::size_t>(j) * ldc + i]);
    }
  }
}

TEST_CASE("Every kernel set's GEMM matches a double loop for all transposes, odd shapes and vectors") {
  const auto sets = AvailableDenseKernels();
  REQUIRE(!sets.empty());
  CHECK(std::string(sets.front()->name) == "generic");
  std::mt19937_64 rng(11);
  const int shapes[][3] = {{256, 128, 256}, {37, 5, 19}, {1, 40, 33}, {18, 1, 256}, {1, 1, 7}, {65, 3, 1}};
  for (const DenseKernels* k : sets) {
    for (const auto& s : shapes) {
      for (int t = 0; t < 4; ++t) {
        CheckGemm<float>(*k, t & 1, t & 2, s[0], s[1], s[2], t == 1 ? 1.0f : 0.0f, rng);
        CheckGemm<double>(*k, t & 1, t & 2, s[0], s[1], s[2], t == 2 ? 1.0 : 0.0, rng);
      }
    }
  }
}

TEST_CASE("Every kernel set's bias + activation, its backward pass and row sums match loops") {
  std::mt19937_64 rng(12);
  const int rows = 37, cols = 9, ld = 41;
  const auto bias = Random<float>(rows, rng);
  const auto y0 = Random<float>(static_cast<std::size_t>(ld) * cols, rng, 3.0);
  for (const DenseKernels* k : AvailableDenseKernels()) {
    CAPTURE(k->name);
    for (Activation act : {Activation::kIdentity, Activation::kTanh, Activation::kRelu}) {
      auto y = y0;
      k->f32.bias_activation(act, rows, cols, bias.data(), y.data(), ld);
      double worst = 0.0;
      for (int j = 0; j < cols; ++j) {
        for (int i = 0; i < rows; ++i) {
          const double z = double(y0[static_cast<std::size_t>(j) * ld + i]) + double(bias[i]);
          const double want = act == Activation::kTanh ? std::tanh(z) : act == Activation::kRelu ? std::max(z, 0.0) : z;
          worst = std::max(worst, std::abs(y[static_cast<std::size_t>(j) * ld + i] - want));
        }
      }
      // One float rounding of z (|z| <= 4) and, for tanh, Eigen's rational
      // approximation (a few ulp): 4 * 2^-24 + 4e-7.
      CHECK(worst <= 7e-7);
    }
    // Backward: d *= 1 - a^2 (tanh), d *= [a > 0] (relu), in float.
    const auto a = Random<float>(static_cast<std::size_t>(ld) * cols, rng);
    const auto d0 = Random<float>(static_cast<std::size_t>(ld) * cols, rng);
    auto d = d0;
    k->f32.activation_backward(Activation::kTanh, rows, cols, a.data(), ld, d.data(), ld);
    auto r = d0;
    k->f32.activation_backward(Activation::kRelu, rows, cols, a.data(), ld, r.data(), ld);
    for (int j = 0; j < cols; ++j) {
      for (int i = 0; i < rows; ++i) {
        const std::size_t at = static_cast<std::size_t>(j) * ld + i;
        // Float roundings of a^2, 1 - a^2 and the product: |d0| (a^2 + 1) u + |want| u.
        const double want = double(d0[at]) * (1.0 - double(a[at]) * a[at]);
        const double u = 0x1p-24;
        CHECK(std::abs(d[at] - want) <= 2.0 * std::abs(d0[at]) * u + std::abs(want) * u);
        CHECK(r[at] == (a[at] > 0.0f ? d0[at] : 0.0f));
      }
    }
    std::vector<float> sums(rows, 1.0f);
    k->f32.row_sum_add(rows, cols, d0.data(), ld, sums.data());
    for (int i = 0; i < rows; ++i) {
      double want = 1.0;
      for (int j = 0; j < cols; ++j) want += d0[static_cast<std::size_t>(j) * ld + i];
      CHECK(sums[i] == Approx(want).margin(cols * 2e-7));
    }
  }
}

TEST_CASE("Every kernel set's Adam step follows PyTorch's formula") {
  std::mt19937_64 rng(13);
  const int n = 100;  // 6 chunks of 16 and a remainder
  const auto p0 = Random<float>(n, rng), g = Random<float>(n, rng), m0 = Random<float>(n, rng);
  auto v0 = Random<float>(n, rng);
  for (float& x : v0) x = std::abs(x);
  AdamCoefficients c;
  c.step_size = 1e-3 / (1.0 - std::pow(0.9, 3.0));
  c.sqrt_bias2 = std::sqrt(1.0 - std::pow(0.999, 3.0));
  for (const DenseKernels* k : AvailableDenseKernels()) {
    CAPTURE(k->name);
    auto p = p0, m = m0, v = v0;
    k->f32.adam_step(n, p.data(), g.data(), m.data(), v.data(), c);
    for (int i = 0; i < n; ++i) {
      const double mi = 0.9 * m0[i] + 0.1 * g[i];
      const double vi = 0.999 * v0[i] + 0.001 * double(g[i]) * g[i];
      const double pi = p0[i] - c.step_size * mi / (std::sqrt(vi) / c.sqrt_bias2 + c.epsilon);
      CHECK(m[i] == Approx(mi).epsilon(1e-6).margin(1e-7));
      CHECK(v[i] == Approx(vi).epsilon(1e-6).margin(1e-9));
      CHECK(p[i] == Approx(pi).epsilon(1e-6).margin(1e-7));
    }
  }
}

// The same computation on copies of the data at every offset within a 64-byte
// line must give the same bits: no kernel may choose its code path by address.
TEST_CASE("Kernel results do not depend on the data's addresses") {
  std::mt19937_64 rng(14);
  const int m = 37, n = 13, k = 21;
  const auto a = Random<float>(static_cast<std::size_t>(m) * k, rng);
  const auto b = Random<float>(static_cast<std::size_t>(k) * n, rng);
  const auto bias = Random<float>(m, rng);
  for (const DenseKernels* set : AvailableDenseKernels()) {
    CAPTURE(set->name);
    std::vector<float> reference;
    for (int offset = 0; offset < 16; ++offset) {
      std::vector<float> buffer(a.size() + b.size() + bias.size() + static_cast<std::size_t>(m) * n + 4 * 16 + 64);
      float* pa = buffer.data() + offset;
      float* pb = pa + a.size() + 1;
      float* pbias = pb + b.size() + 3;
      float* pc = pbias + bias.size() + 5;
      std::copy(a.begin(), a.end(), pa);
      std::copy(b.begin(), b.end(), pb);
      std::copy(bias.begin(), bias.end(), pbias);
      set->f32.gemm(false, false, m, n, k, pa, m, pb, k, 0.0f, pc, m);
      set->f32.bias_activation(Activation::kTanh, m, n, pbias, pc, m);
      std::vector<float> v(100);
      for (int i = 0; i < 100; ++i) v[static_cast<std::size_t>(i)] = 0.5f;
      std::vector<float> out(pc, pc + static_cast<std::ptrdiff_t>(m) * n);
      set->f32.row_sum_add(m, n, pc, m, pbias);  // reuse pbias as the sums
      out.insert(out.end(), pbias, pbias + m);
      if (offset == 0) {
        reference = out;
      } else {
        CAPTURE(offset);
        CHECK(out == reference);
      }
    }
  }
}

TEST_CASE("ActiveDenseKernels: the most capable set, or the one SAFEDOCK_SIMD names") {
  const auto sets = AvailableDenseKernels();
  const char* wanted = std::getenv("SAFEDOCK_SIMD");
  const auto built = BuiltDenseKernelNames();
  CHECK(std::find(built.begin(), built.end(), "generic") != built.end());
  if (wanted == nullptr || *wanted == '\0') {
    CHECK(&ActiveDenseKernels() == sets.back());
  } else if (std::string(wanted) == "bogus") {
    CHECK_THROWS_WITH(ActiveDenseKernels(),
                      Catch::Contains("SAFEDOCK_SIMD=bogus") && Catch::Contains("this CPU runs: generic"));
  } else {
    CHECK(std::string(ActiveDenseKernels().name) == wanted);
  }
}

}  // namespace
}  // namespace safedock::nn
