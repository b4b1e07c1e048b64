#include "version.h"

#include <exception>

#include "safedock/learning/nn/dense_kernels.h"

namespace safedock::apps {

std::string VersionText() {
  std::string built;
  for (const std::string& name : nn::BuiltDenseKernelNames()) built += (built.empty() ? "" : ", ") + name;
  std::string active;
  try {
    active = nn::ActiveDenseKernels().name;
  } catch (const std::exception& e) {  // SAFEDOCK_SIMD names a set this CPU cannot run
    active = std::string("none (") + e.what() + ")";
  }
  return std::string("safedock ") + SAFEDOCK_VERSION + "\n" +
#ifdef SAFEDOCK_WITH_PLANNING
         "planning: on (OMPL, Ipopt, FCL)\n" +
#else
         "planning: off\n" +
#endif
#ifdef SAFEDOCK_WITH_MPI
         "MPI: on\n" +
#else
         "MPI: off\n" +
#endif
         "SIMD kernels: built " + built + "; this CPU runs " + active + "\n";
}

}  // namespace safedock::apps
