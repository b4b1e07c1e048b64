#pragma once
/// @file
/// IsProcessRunning: whether a process id names a live process (for stale temporaries).

#include <signal.h>

#include <cerrno>

namespace safedock::internal {

/// Whether `pid` (> 0) names a running process: kill(pid, 0) succeeds, or fails only
/// because the process belongs to another user. A pid reused by a new process counts
/// as running, so its owner's leftovers are kept (the safe side).
inline bool IsProcessRunning(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace safedock::internal
