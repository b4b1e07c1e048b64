#include "safedock/common/output_folder.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "safedock/common/atomic_file.h"
#include "safedock/common/internal/process.h"

namespace safedock {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const std::string& what, const std::string& path, int code) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(code));
}

// The folder holding `path` ("." for a bare name).
std::string FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// Makes renames in `folder` durable; a file system that cannot sync folders (EINVAL)
// has nothing to make durable.
void SyncFolder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) Fail("open the folder", folder, errno);
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const int code = errno;
    ::close(fd);
    Fail("sync the folder", folder, code);
  }
  ::close(fd);
}

// Removes the siblings "<final>.tmp.<pid>" and "<final>.old.<pid>" of processes that
// no longer run (the caller holds the lock of `final_path`).
void RemoveStaleSiblings(const std::string& final_path) {
  const std::string base = fs::path(final_path).filename().string();
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(FolderOf(final_path), error)) {
    const std::string name = entry.path().filename().string();
    for (const char* kind : {".tmp.", ".old."}) {
      const std::string prefix = base + kind;
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string pid = name.substr(prefix.size());
      if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (!internal::IsProcessRunning(std::stol(pid))) fs::remove_all(entry.path(), error);
    }
  }
}

// Throws unless the existing `folder` may be replaced (ExistingOutput::kReplace).
void RequireReplaceable(const std::string& folder) {
  std::error_code error;
  if (fs::is_empty(folder, error) || fs::exists(fs::path(folder) / OutputFolder::kMarker, error)) return;
  throw std::runtime_error("'" + folder + "' exists and does not hold safedock results (no " +
                           OutputFolder::kMarker + " file), so it is not replaced: remove it or choose another folder");
}

// Checks what exists at the final path before anything is computed.
void CheckExisting(const std::string& path, bool files_beside, ExistingOutput existing) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(path, error);
  if (!fs::exists(status)) return;
  if (files_beside) {
    if (fs::is_directory(fs::status(path, error))) {
      throw std::runtime_error("'" + path + "' is a folder, expected the name of a file to write");
    }
    return;
  }
  if (existing == ExistingOutput::kRefuse) {
    throw std::runtime_error("'" + path + "' exists; choose another folder");
  }
  if (fs::is_symlink(status)) {
    throw std::runtime_error("'" + path + "' is a symbolic link; name the folder itself");
  }
  if (!fs::is_directory(status)) throw std::runtime_error("'" + path + "' exists and is not a folder");
  RequireReplaceable(path);
}

}  // namespace

OutputFolder OutputFolder::Folder(const std::string& folder, ExistingOutput existing) {
  return OutputFolder(folder, false, existing);
}

OutputFolder OutputFolder::FilesBeside(const std::string& main_file) {
  return OutputFolder(main_file, true, ExistingOutput::kReplace);
}

OutputFolder::OutputFolder(const std::string& path, bool files_beside, ExistingOutput existing)
    : lock_(path), files_beside_(files_beside), temporary_(lock_.folder() + ".tmp." + std::to_string(::getpid())) {
  CheckExisting(final_path(), files_beside_, existing);
  RemoveStaleSiblings(final_path());
  std::error_code error;
  fs::remove_all(temporary_, error);  // a dead process's, that had our pid
  if (::mkdir(temporary_.c_str(), 0755) != 0) Fail("create the temporary folder", temporary_, errno);
  if (!files_beside_) {
    try {
      WriteFileAtomically(File(kMarker), "safedock results: the next command writing this folder replaces it whole\n");
    } catch (...) {
      fs::remove_all(temporary_, error);
      throw;
    }
  }
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code error;
  fs::remove_all(temporary_, error);
}

void OutputFolder::Commit() {
  if (committed_) throw std::logic_error("OutputFolder::Commit: '" + final_path() + "' is already committed");
  if (files_beside_) {
    CommitFiles();
  } else {
    CommitFolder();
  }
  committed_ = true;
  SyncFolder(FolderOf(final_path()));
}

void OutputFolder::CommitFolder() {
  const std::string& target = final_path();
  std::error_code error;
  if (!fs::exists(fs::symlink_status(target, error))) {
    if (std::rename(temporary_.c_str(), target.c_str()) != 0) Fail("move the results into", target, errno);
    return;
  }
  // Swap the new folder with the old one in one step, then remove the old one.
  if (::renameat2(AT_FDCWD, temporary_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(temporary_, error);  // the old results
    return;
  }
  if (errno != EINVAL && errno != ENOSYS) Fail("replace the results in", target, errno);
  // A file system without the exchange: move the old folder aside first.
  const std::string old = target + ".old." + std::to_string(::getpid());
  if (std::rename(target.c_str(), old.c_str()) != 0) Fail("move the old results aside from", target, errno);
  if (std::rename(temporary_.c_str(), target.c_str()) != 0) {
    const int code = errno;
    std::rename(old.c_str(), target.c_str());
    Fail("move the results into", target, code);
  }
  fs::remove_all(old, error);
}

void OutputFolder::CommitFiles() {
  const std::string folder = FolderOf(final_path());
  const std::string main = fs::path(final_path()).filename().string();
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(temporary_)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  const auto main_at = std::find(names.begin(), names.end(), main);
  if (main_at != names.end()) std::rotate(main_at, main_at + 1, names.end());  // the main file last
  std::vector<std::string> moved;
  for (const std::string& name : names) {
    const std::string target = folder + "/" + name;
    if (std::rename((temporary_ + "/" + name).c_str(), target.c_str()) != 0) {
      const int code = errno;
      for (const std::string& done : moved) ::unlink(done.c_str());
      Fail("move the result into", target, code);
    }
    moved.push_back(target);
  }
  std::error_code error;
  fs::remove_all(temporary_, error);
}

}  // namespace safedock
