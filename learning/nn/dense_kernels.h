#pragma once
/// @file
/// DenseKernels: the dense-network kernels (matrix products, bias + activation,
/// their backward passes, Adam's update) compiled once per instruction set and
/// chosen at run time for the CPU found.
///
/// Each instruction set's kernels live in their own object file, compiled from
/// dense_kernels_isa.cc with that set's flags and with Eigen renamed into a private
/// namespace, so no code or data layout that depends on the instruction set crosses
/// this interface: it passes raw column-major arrays only, and the kernels allocate
/// and free their own workspace. A program that links safedock is built with any
/// flags (or none) and still gets the fastest kernels its CPU runs.

#include <string>
#include <vector>

#include "safedock/learning/nn/activation_kind.h"

namespace safedock::nn {

/// Adam's per-step coefficients (see Adam): p -= step_size m / (sqrt(v) / sqrt_bias2 + epsilon).
struct AdamCoefficients {
  double beta1 = 0.9;
  double beta2 = 0.999;
  double step_size = 0.0;   ///< learning_rate / (1 - beta1^t)
  double sqrt_bias2 = 1.0;  ///< sqrt(1 - beta2^t)
  double epsilon = 1e-8;
};

/// The kernels for one scalar type. All matrices are column-major with a leading
/// dimension (the distance between columns, >= rows); outputs never alias inputs
/// unless stated.
template <typename T>
struct DenseKernelSet {
  /// C = op(A) op(B) + beta C with op(A) m x k and op(B) k x n (op = transpose where
  /// the flag says so); beta is 0 (C is overwritten, its old values unread) or 1.
  void (*gemm)(bool transpose_a, bool transpose_b, int m, int n, int k, const T* a, int lda, const T* b, int ldb,
               T beta, T* c, int ldc);
  /// Y = f(Y + b), b added to every column (in place), f the activation.
  void (*bias_activation)(Activation act, int rows, int cols, const T* bias, T* y, int ldy);
  /// D = f'(z) .* D in place, f' computed from the activation's output A = f(z).
  void (*activation_backward)(Activation act, int rows, int cols, const T* a, int lda, T* d, int ldd);
  /// sums += the row sums of X (rows x cols).
  void (*row_sum_add)(int rows, int cols, const T* x, int ldx, T* sums);
  /// One Adam update of n parameters: m, v and p in place, g read.
  void (*adam_step)(int n, T* p, const T* g, T* m, T* v, const AdamCoefficients& c);
};

/// One instruction set's kernels for float and double.
struct DenseKernels {
  const char* name;  ///< "generic", "x86-64-v3" (AVX2 + FMA) or "x86-64-v4" (AVX-512)
  DenseKernelSet<float> f32;
  DenseKernelSet<double> f64;

  template <typename T>
  const DenseKernelSet<T>& For() const {
    if constexpr (sizeof(T) == sizeof(float)) {
      return f32;
    } else {
      return f64;
    }
  }
};

/// The kernels every dense computation of this process uses: the most capable set
/// the CPU runs, unless the environment variable SAFEDOCK_SIMD names another one
/// ("generic", "x86-64-v3", "x86-64-v4"). Chosen once, on first use. Throws
/// std::runtime_error if SAFEDOCK_SIMD names a set that is unknown, not built or not
/// supported by this CPU.
const DenseKernels& ActiveDenseKernels();

/// The kernel sets built into this library that this CPU can run, generic first.
std::vector<const DenseKernels*> AvailableDenseKernels();

/// The names of the sets built into this library (whether or not the CPU runs them).
std::vector<std::string> BuiltDenseKernelNames();

namespace detail {
// One per instruction set, defined by dense_kernels_isa.cc (only those built).
const DenseKernels& DenseKernelsGeneric();
const DenseKernels& DenseKernelsX86_64V3();
const DenseKernels& DenseKernelsX86_64V4();
}  // namespace detail

}  // namespace safedock::nn
