#pragma once
/// @file
/// WriteFileAtomically: results appear whole or not at all.

#include <string>
#include <vector>

namespace safedock {

/// Writes `contents` to `path` through a temporary file in the same folder,
/// "<path>.tmp.<pid>.XXXXXX" (the writer's process id, then random characters): write,
/// fsync the file, rename it to `path`, fsync the folder. A reader never sees a
/// half-written file, and after a crash the file is the old or the new one. Throws
/// std::runtime_error with the path and the system's reason on failure (and removes
/// the temporary file).
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Removes the temporary files of WriteFileAtomically that processes which no longer
/// run left in `folder` or below it (a run killed while writing a checkpoint leaves
/// one of several MB): "<file>.tmp.<pid>.XXXXXX" whose pid is not a running process,
/// and "<file>.ckpt.tmp.XXXXXX", the form written before names held the pid. Call it
/// only while holding the folder's OutputLock, so that no other writer is at work
/// there. A missing folder has nothing to remove. Returns the removed paths; throws
/// std::runtime_error with the path and the system's reason if one cannot be removed.
std::vector<std::string> RemoveStaleTemporaryFiles(const std::string& folder);

}  // namespace safedock
