#include "safedock/learning/nn/dense_kernels.h"

#include <cstdlib>
#include <stdexcept>

namespace safedock::nn {
namespace {

struct Candidate {
  const DenseKernels& (*table)();
  bool (*supported)();
};

bool Always() { return true; }

// Clang before 15 (Debian 12's clang-14, scripts/fuzz.sh) knows no level names in
// __builtin_cpu_supports: it tests the levels' vector features it knows instead.
#if defined(__clang__) && __clang_major__ < 15
#define SAFEDOCK_CPU_HAS_V3()                                                                           \
  (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") && \
   __builtin_cpu_supports("bmi2"))
#define SAFEDOCK_CPU_HAS_V4()                                                                                     \
  (SAFEDOCK_CPU_HAS_V3() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&         \
   __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
#else
#define SAFEDOCK_CPU_HAS_V3() __builtin_cpu_supports("x86-64-v3")
#define SAFEDOCK_CPU_HAS_V4() __builtin_cpu_supports("x86-64-v4")
#endif

#if defined(SAFEDOCK_HAVE_KERNELS_X86_64_V3)
bool HasV3() {
  __builtin_cpu_init();
  return SAFEDOCK_CPU_HAS_V3() != 0;
}
#endif
#if defined(SAFEDOCK_HAVE_KERNELS_X86_64_V4)
bool HasV4() {
  __builtin_cpu_init();
  return SAFEDOCK_CPU_HAS_V4() != 0;
}
#endif

// Generic first, most capable last.
std::vector<Candidate> Built() {
  std::vector<Candidate> c{{&detail::DenseKernelsGeneric, &Always}};
#if defined(SAFEDOCK_HAVE_KERNELS_X86_64_V3)
  c.push_back({&detail::DenseKernelsX86_64V3, &HasV3});
#endif
#if defined(SAFEDOCK_HAVE_KERNELS_X86_64_V4)
  c.push_back({&detail::DenseKernelsX86_64V4, &HasV4});
#endif
  return c;
}

const DenseKernels& Select() {
  const std::vector<const DenseKernels*> available = AvailableDenseKernels();
  const char* wanted = std::getenv("SAFEDOCK_SIMD");
  if (wanted == nullptr || *wanted == '\0') return *available.back();
  for (const DenseKernels* k : available) {
    if (std::string(k->name) == wanted) return *k;
  }
  std::string built;
  for (const std::string& name : BuiltDenseKernelNames()) built += (built.empty() ? "" : ", ") + name;
  std::string runs;
  for (const DenseKernels* k : available) runs += (runs.empty() ? "" : ", ") + std::string(k->name);
  throw std::runtime_error("SAFEDOCK_SIMD=" + std::string(wanted) + ": not a kernel set this CPU runs (built: " +
                           built + "; this CPU runs: " + runs + ")");
}

}  // namespace

std::vector<const DenseKernels*> AvailableDenseKernels() {
  std::vector<const DenseKernels*> out;
  for (const Candidate& c : Built()) {
    if (c.supported()) out.push_back(&c.table());
  }
  return out;
}

std::vector<std::string> BuiltDenseKernelNames() {
  std::vector<std::string> out;
  for (const Candidate& c : Built()) out.emplace_back(c.table().name);
  return out;
}

const DenseKernels& ActiveDenseKernels() {
  static const DenseKernels& active = Select();
  return active;
}

}  // namespace safedock::nn
