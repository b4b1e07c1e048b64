#pragma once
/// @file
/// How many threads a command uses by default: the cores this process may run on.

namespace safedock {

/// The number of cores this process may run on: its CPU affinity mask
/// (sched_getaffinity, so taskset, cgroups' cpusets and Slurm's bindings count), else
/// std::thread::hardware_concurrency(); at least 1.
int AvailableCores();

/// The default thread count of a command: AvailableCores() divided among the MPI ranks
/// on this node (OMPI_COMM_WORLD_LOCAL_SIZE under Open MPI's mpirun, MPI_LOCALNRANKS
/// under MPICH's), at least 1. `cores` and `local_ranks_text` (the variable's value, null
/// if unset) are the inputs, so that the rule can be tested without the environment.
int DefaultThreadCount(int cores, const char* local_ranks_text);

/// DefaultThreadCount(AvailableCores(), this process's environment).
int DefaultThreadCount();

}  // namespace safedock
