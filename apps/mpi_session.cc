#include "mpi_session.h"

#include <stdlib.h>  // setenv

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef SAFEDOCK_WITH_MPI
// The C API only: Open MPI's and MPICH's mpi.h pull in the deprecated C++ bindings
// (which need libmpi_cxx) when compiled as C++, unless told not to.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace safedock::apps {

namespace {

// Whether an MPI launcher (mpirun/mpiexec of Open MPI or MPICH, Slurm's srun) started
// this process, from the variables it sets.
[[maybe_unused]] bool StartedByLauncher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

// The number of processes a launcher started, from its environment (1 if none says).
[[maybe_unused]] int LauncherWorldSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    if (const char* value = std::getenv(name)) {
      const int n = std::atoi(value);
      if (n > 1) return n;
    }
  }
  return 1;
}

// One process as a ProcessGroup.
class LocalProcessGroup final : public rl::ProcessGroup {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<std::string> AllGather(const std::string& bytes) const override { return {bytes}; }
};

}  // namespace

std::vector<int> RankShare(int n, int rank, int size) {
  if (size < 1 || rank < 0 || rank >= size) {
    throw std::invalid_argument("RankShare: rank " + std::to_string(rank) + " of " + std::to_string(size));
  }
  std::vector<int> share;
  for (int k = rank; k < n; k += size) share.push_back(k);
  return share;
}

#ifdef SAFEDOCK_WITH_MPI

namespace {

// Throws std::runtime_error naming `what` if an MPI call did not succeed.
void Check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(text, length));
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  // Outside a launcher this is one process, and MPI stays untouched: a singleton
  // MPI_Init costs Open MPI most of a second and a helper daemon per command.
  if (!StartedByLauncher()) return;
  // A rank that waits in a collective for slower ones yields its core (Open MPI spins
  // otherwise): the collectives are rare (one per batch of episodes) and their latency
  // does not matter, but a spinning rank takes a core from another rank's threads on a
  // shared or oversubscribed node. The user's own setting wins.
  ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", /*overwrite=*/0);
  int already = 0;
  Check(MPI_Initialized(&already), "MPI_Initialized");
  if (!already) {
    Check(MPI_Init(argc, argv), "MPI_Init");
    initialized_here_ = true;
  }
  // Errors are returned, not fatal, so that they become exceptions with a message.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
}

MpiSession::~MpiSession() {
  if (!initialized_here_) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

bool MpiSession::built_with_mpi() { return true; }

namespace {

// Every rank's `bytes` on every rank of `comm` (of `size` ranks): MPI_Allgather of the
// sizes, then MPI_Allgatherv of the bytes.
std::vector<std::string> AllGatherOn(MPI_Comm comm, int size, const std::string& bytes, const char* who) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::length_error(std::string(who) + ": " + std::to_string(bytes.size()) + " bytes on one rank");
  }
  int mine = static_cast<int>(bytes.size());
  std::vector<int> sizes(static_cast<std::size_t>(size));
  Check(MPI_Allgather(&mine, 1, MPI_INT, sizes.data(), 1, MPI_INT, comm), "MPI_Allgather");
  std::vector<int> offsets(sizes.size());
  long long total = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    offsets[r] = static_cast<int>(total);
    total += sizes[r];
    if (total > std::numeric_limits<int>::max()) {
      throw std::length_error(std::string(who) + ": more than 2^31 - 1 bytes in all");
    }
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  Check(MPI_Allgatherv(bytes.data(), mine, MPI_BYTE, all.data(), sizes.data(), offsets.data(), MPI_BYTE, comm),
        "MPI_Allgatherv");
  std::vector<std::string> out;
  for (std::size_t r = 0; r < sizes.size(); ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

// The ranks of one communicator as a ProcessGroup; frees the communicator it owns.
class MpiProcessGroup final : public rl::ProcessGroup {
 public:
  MpiProcessGroup(MPI_Comm comm, bool owned) : comm_(comm), owned_(owned) {
    MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
    Check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
  }
  ~MpiProcessGroup() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owned_ && !finalized) MPI_Comm_free(&comm_);
  }
  MpiProcessGroup(const MpiProcessGroup&) = delete;
  MpiProcessGroup& operator=(const MpiProcessGroup&) = delete;
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> AllGather(const std::string& bytes) const override {
    if (size_ == 1) return {bytes};
    return AllGatherOn(comm_, size_, bytes, "ProcessGroup::AllGather");
  }

 private:
  MPI_Comm comm_;
  bool owned_;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

std::vector<std::string> MpiSession::AllGather(const std::string& bytes) const {
  if (size_ == 1) return {bytes};  // also outside a launcher, where MPI is not initialized
  return AllGatherOn(MPI_COMM_WORLD, size_, bytes, "MpiSession::AllGather");
}

std::unique_ptr<rl::ProcessGroup> MpiSession::WorldGroup() const {
  if (size_ == 1) return std::make_unique<LocalProcessGroup>();
  return std::make_unique<MpiProcessGroup>(MPI_COMM_WORLD, false);
}

std::unique_ptr<rl::ProcessGroup> MpiSession::SplitGroup(int color) const {
  if (color < 0) throw std::invalid_argument("MpiSession::SplitGroup: color " + std::to_string(color) + " < 0");
  if (size_ == 1) return std::make_unique<LocalProcessGroup>();
  MPI_Comm comm = MPI_COMM_NULL;
  Check(MPI_Comm_split(MPI_COMM_WORLD, color, rank_, &comm), "MPI_Comm_split");
  return std::make_unique<MpiProcessGroup>(comm, true);
}

std::string MpiSession::Broadcast(const std::string& bytes, int root) const {
  if (size_ == 1) return bytes;
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::length_error("MpiSession::Broadcast: " + std::to_string(bytes.size()) + " bytes");
  }
  int n = static_cast<int>(bytes.size());
  Check(MPI_Bcast(&n, 1, MPI_INT, root, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = rank_ == root ? bytes : std::string(static_cast<std::size_t>(n), '\0');
  Check(MPI_Bcast(out.data(), n, MPI_BYTE, root, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

void MpiSession::Barrier() const {
  if (size_ > 1) Check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

void MpiSession::Abort(int code) const {
  std::fflush(stdout);
  std::fflush(stderr);
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);  // not initialized (outside a launcher), or an MPI_Abort that returned
}

#else  // one process

MpiSession::MpiSession(int*, char***) {
  if (const int n = LauncherWorldSize(); n > 1) {
    throw std::runtime_error("this safedock was built without MPI but started as one of " + std::to_string(n) +
                             " processes (mpirun?): every process would run the whole job; install "
                             "libopenmpi-dev (scripts/install-deps.sh) and rebuild, or run one process");
  }
}

MpiSession::~MpiSession() = default;

bool MpiSession::built_with_mpi() { return false; }

std::vector<std::string> MpiSession::AllGather(const std::string& bytes) const { return {bytes}; }

std::string MpiSession::Broadcast(const std::string& bytes, int) const { return bytes; }

void MpiSession::Barrier() const {}

std::unique_ptr<rl::ProcessGroup> MpiSession::WorldGroup() const { return std::make_unique<LocalProcessGroup>(); }

std::unique_ptr<rl::ProcessGroup> MpiSession::SplitGroup(int color) const {
  if (color < 0) throw std::invalid_argument("MpiSession::SplitGroup: color " + std::to_string(color) + " < 0");
  return std::make_unique<LocalProcessGroup>();
}

void MpiSession::Abort(int code) const {
  std::fflush(stdout);
  std::fflush(stderr);
  std::exit(code);
}

#endif

}  // namespace safedock::apps
