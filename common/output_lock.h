#pragma once
/// @file
/// OutputLock: one process at a time writes an output folder.

#include <string>
#include <vector>

namespace safedock {

/// An exclusive lock on the output folder `folder`, held from construction to
/// destruction: a `flock` on the sibling file `folder.lock`, which holds the owner's
/// process id. The kernel releases the lock when the process ends, however it ends,
/// so a killed run leaves at most an unlocked `folder.lock` that the next run takes
/// over; the destructor removes the file. The folder itself need not exist: the
/// missing folders above it are created, and removed again by the destructor if they
/// are still empty (a command that failed leaves nothing behind). Trailing slashes are
/// dropped and a last component "." or ".." is resolved, so the lock file is always a
/// sibling of the folder. The lock is not inherited by child processes.
class OutputLock {
 public:
  /// Takes the lock without waiting. Throws std::runtime_error "the output folder
  /// '<folder>' is in use by process <pid> (lock file '<folder>.lock'); wait for it
  /// to end or choose another folder" if another process (or another OutputLock of
  /// this one) holds it, or with the path and the system's reason if the lock file
  /// cannot be created.
  explicit OutputLock(const std::string& folder);
  /// Releases the lock and removes the lock file.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  /// The locked folder (as given, without trailing slashes).
  const std::string& folder() const { return folder_; }
  /// The lock file, `folder` + ".lock".
  const std::string& lock_file() const { return lock_file_; }

 private:
  void RemoveCreatedParents() const;

  std::string folder_;
  std::string lock_file_;
  std::vector<std::string> created_parents_;  // the deepest first
  int fd_ = -1;
};

}  // namespace safedock
