#include "safedock/common/available_cores.h"

#include <sched.h>

#include <algorithm>
#include <cstdlib>
#include <thread>

namespace safedock {

int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int count = CPU_COUNT(&set);
    if (count > 0) return count;
  }
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int DefaultThreadCount(int cores, const char* local_ranks_text) {
  cores = std::max(1, cores);
  if (local_ranks_text == nullptr) return cores;
  char* end = nullptr;
  const long ranks = std::strtol(local_ranks_text, &end, 10);
  if (end == local_ranks_text || *end != '\0' || ranks < 1) return cores;  // not a count: ignored
  return static_cast<int>(std::max(1L, cores / ranks));
}

int DefaultThreadCount() {
  const char* open_mpi = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
  return DefaultThreadCount(AvailableCores(), open_mpi != nullptr ? open_mpi : std::getenv("MPI_LOCALNRANKS"));
}

}  // namespace safedock
