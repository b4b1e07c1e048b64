// The dense kernels for one instruction set. learning/CMakeLists.txt compiles this
// file once per set, each time with that set's -march level and with
//   SAFEDOCK_KERNEL_TABLE   the name of the table function defined here, and
//   Eigen=<private name>    Eigen's namespace renamed,
// so that the Eigen templates instantiated here (vectorised for this set) can never
// be merged by the linker with the library's own baseline instantiations. Only raw
// arrays cross into and out of this file (dense_kernels.h); everything else has
// internal linkage. tests/learning/kernel_symbols_test checks that the object file
// exports nothing else.

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

#include "safedock/learning/nn/dense_kernels.h"

#ifndef SAFEDOCK_KERNEL_TABLE
#error "SAFEDOCK_KERNEL_TABLE must name the table function (see learning/CMakeLists.txt)"
#endif

namespace safedock::nn::detail {
namespace {

template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using ConstMatrixMap = Eigen::Map<const Matrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;
template <typename T>
using MatrixMap = Eigen::Map<Matrix<T>, Eigen::Unaligned, Eigen::OuterStride<>>;

// The GEMM's packing buffers, kept per thread and grown as needed, so that a
// product allocates nothing in steady state (Eigen's own blocking would allocate
// and free them on every call above 128 KB).
class PackingBuffer {
 public:
  PackingBuffer() = default;
  PackingBuffer(const PackingBuffer&) = delete;
  PackingBuffer& operator=(const PackingBuffer&) = delete;
  ~PackingBuffer() { std::free(data_); }

  void* Get(std::size_t bytes) {
    if (bytes > capacity_) {
      std::free(data_);
      capacity_ = (bytes + kAlign - 1) / kAlign * kAlign;
      data_ = std::aligned_alloc(kAlign, capacity_);
      if (data_ == nullptr) throw std::bad_alloc();
    }
    return data_;
  }

 private:
  static constexpr std::size_t kAlign = 64;  // a cache line; Eigen needs <= 64
  void* data_ = nullptr;
  std::size_t capacity_ = 0;
};

thread_local PackingBuffer tls_block_a;
thread_local PackingBuffer tls_block_b;

// Eigen's blocking sizes (kc depends on k and the cache sizes only) over the
// thread's buffers.
template <typename T>
class ReusedBlocking : public Eigen::internal::level3_blocking<T, T> {
 public:
  ReusedBlocking(Eigen::Index m, Eigen::Index n, Eigen::Index k) {
    this->m_mc = m;
    this->m_nc = n;
    this->m_kc = k;
    Eigen::internal::computeProductBlockingSizes<T, T, 1, Eigen::Index>(this->m_kc, this->m_mc, this->m_nc, 1);
    this->m_blockA = static_cast<T*>(tls_block_a.Get(sizeof(T) * static_cast<std::size_t>(this->m_mc * this->m_kc)));
    this->m_blockB = static_cast<T*>(tls_block_b.Get(sizeof(T) * static_cast<std::size_t>(this->m_kc * this->m_nc)));
  }
};

// C += op(A) op(B) through Eigen's packed GEMM (gebp) for every shape, vectors
// included: packing copies the operands into aligned panels, so each entry's
// summation order depends on the shapes only, never on where the arrays lie in
// memory (Eigen's GEMV and coefficient-based paths peel by address).
template <typename T, int LhsOrder, int RhsOrder>
void PackedGemm(int m, int n, int k, const T* a, int lda, const T* b, int ldb, T* c, int ldc) {
  using Product = Eigen::internal::general_matrix_matrix_product<Eigen::Index, T, LhsOrder, false, T, RhsOrder, false,
                                                                 Eigen::ColMajor, 1>;
  ReusedBlocking<T> blocking(m, n, k);
  Product::run(m, n, k, a, lda, b, ldb, c, 1, ldc, T(1), blocking, nullptr);
}

template <typename T>
void Gemm(bool transpose_a, bool transpose_b, int m, int n, int k, const T* a, int lda, const T* b, int ldb, T beta,
          T* c, int ldc) {
  if (m <= 0 || n <= 0) return;
  if (beta == T(0)) MatrixMap<T>(c, m, n, Eigen::OuterStride<>(ldc)).setZero();
  if (k <= 0) return;
  // A transposed column-major matrix is the same array read row-major.
  constexpr int kCol = Eigen::ColMajor;
  constexpr int kRow = Eigen::RowMajor;
  if (!transpose_a && !transpose_b) {
    PackedGemm<T, kCol, kCol>(m, n, k, a, lda, b, ldb, c, ldc);
  } else if (!transpose_a) {
    PackedGemm<T, kCol, kRow>(m, n, k, a, lda, b, ldb, c, ldc);
  } else if (!transpose_b) {
    PackedGemm<T, kRow, kCol>(m, n, k, a, lda, b, ldb, c, ldc);
  } else {
    PackedGemm<T, kRow, kRow>(m, n, k, a, lda, b, ldb, c, ldc);
  }
}

// Element-wise work runs in fixed-size chunks (remainders padded), so which entries
// take the vector path and which the scalar one never depends on the address: the
// vector tanh uses fused multiply-adds, the scalar one need not (and this file is
// compiled with -ffp-contract=off, so no other expression is fused behind our back).
constexpr int kChunk = 16;

template <typename T, typename Y, typename B>
void ApplyBiasActivation(Activation act, Y& y, const B& b) {
  switch (act) {
    case Activation::kIdentity: y += b; return;
    case Activation::kTanh: y = (y + b).tanh(); return;
    case Activation::kRelu: y = (y + b).max(T(0)); return;
  }
}

template <typename T>
void BiasActivationColumn(Activation act, int rows, const T* bias, T* y) {
  using Chunk = Eigen::Array<T, kChunk, 1>;
  int i = 0;
  for (; i + kChunk <= rows; i += kChunk) {
    Eigen::Map<Chunk> yc(y + i);
    const Eigen::Map<const Chunk> bc(bias + i);
    ApplyBiasActivation<T>(act, yc, bc);
  }
  if (i == rows) return;
  Chunk yc = Chunk::Zero();
  Chunk bc = Chunk::Zero();
  const int rest = rows - i;
  for (int r = 0; r < rest; ++r) {
    yc[r] = y[i + r];
    bc[r] = bias[i + r];
  }
  ApplyBiasActivation<T>(act, yc, bc);
  for (int r = 0; r < rest; ++r) y[i + r] = yc[r];
}

template <typename T>
void BiasActivation(Activation act, int rows, int cols, const T* bias, T* y, int ldy) {
  for (int j = 0; j < cols; ++j) BiasActivationColumn(act, rows, bias, y + static_cast<std::ptrdiff_t>(j) * ldy);
}

template <typename T>
void ActivationBackward(Activation act, int rows, int cols, const T* a, int lda, T* d, int ldd) {
  const ConstMatrixMap<T> A(a, rows, cols, Eigen::OuterStride<>(lda));
  MatrixMap<T> D(d, rows, cols, Eigen::OuterStride<>(ldd));
  switch (act) {
    case Activation::kIdentity: return;
    case Activation::kTanh: D.array() *= T(1) - A.array().square(); return;
    case Activation::kRelu: D = (A.array() > T(0)).select(D, T(0)); return;
  }
}

// Column after column, so every row's sum has the same order (sequential in j).
template <typename T>
void RowSumAdd(int rows, int cols, const T* x, int ldx, T* sums) {
  using Chunk = Eigen::Array<T, kChunk, 1>;
  for (int j = 0; j < cols; ++j) {
    const T* column = x + static_cast<std::ptrdiff_t>(j) * ldx;
    int i = 0;
    for (; i + kChunk <= rows; i += kChunk) Eigen::Map<Chunk>(sums + i) += Eigen::Map<const Chunk>(column + i);
    for (; i < rows; ++i) sums[i] += column[i];
  }
}

template <typename T, typename P, typename G, typename M, typename V>
void AdamChunk(P& p, const G& g, M& m, V& v, const AdamCoefficients& c) {
  const T beta1 = static_cast<T>(c.beta1);
  const T beta2 = static_cast<T>(c.beta2);
  m = beta1 * m + (T(1) - beta1) * g;
  v = beta2 * v + (T(1) - beta2) * g * g;
  p -= static_cast<T>(c.step_size) * m / (v.sqrt() / static_cast<T>(c.sqrt_bias2) + static_cast<T>(c.epsilon));
}

template <typename T>
void AdamStep(int n, T* p, const T* g, T* m, T* v, const AdamCoefficients& c) {
  using Chunk = Eigen::Array<T, kChunk, 1>;
  int i = 0;
  for (; i + kChunk <= n; i += kChunk) {
    Eigen::Map<Chunk> pc(p + i), mc(m + i), vc(v + i);
    const Eigen::Map<const Chunk> gc(g + i);
    AdamChunk<T>(pc, gc, mc, vc, c);
  }
  if (i == n) return;
  Chunk pc = Chunk::Zero(), gc = Chunk::Zero(), mc = Chunk::Zero(), vc = Chunk::Zero();
  const int rest = n - i;
  for (int r = 0; r < rest; ++r) {
    pc[r] = p[i + r];
    gc[r] = g[i + r];
    mc[r] = m[i + r];
    vc[r] = v[i + r];
  }
  AdamChunk<T>(pc, gc, mc, vc, c);
  for (int r = 0; r < rest; ++r) {
    p[i + r] = pc[r];
    m[i + r] = mc[r];
    v[i + r] = vc[r];
  }
}

template <typename T>
constexpr DenseKernelSet<T> MakeSet() {
  return DenseKernelSet<T>{&Gemm<T>, &BiasActivation<T>, &ActivationBackward<T>, &RowSumAdd<T>, &AdamStep<T>};
}

#define SAFEDOCK_STRINGIFY2(x) #x
#define SAFEDOCK_STRINGIFY(x) SAFEDOCK_STRINGIFY2(x)

constexpr DenseKernels kKernels{SAFEDOCK_STRINGIFY(SAFEDOCK_KERNEL_NAME), MakeSet<float>(), MakeSet<double>()};

}  // namespace

const DenseKernels& SAFEDOCK_KERNEL_TABLE() { return kKernels; }

}  // namespace safedock::nn::detail
