#include "safedock/common/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace safedock {

namespace fs = std::filesystem;

namespace {

// `folder` without trailing slashes; a last component "." or ".." is resolved
// (absolute, lexically normal), so that "DIR.lock" is a sibling of the folder and
// never a file inside it.
std::string FolderName(const std::string& folder) {
  if (folder.empty()) throw std::invalid_argument("an output folder must have a name, got an empty path");
  std::string name = folder;
  while (name.size() > 1 && name.back() == '/') name.pop_back();
  const std::string last = fs::path(name).filename().string();
  if (last == "." || last == "..") {
    name = fs::absolute(name).lexically_normal().string();
    while (name.size() > 1 && name.back() == '/') name.pop_back();
  }
  if (name == "/") throw std::invalid_argument("the file-system root '/' cannot be an output folder");
  return name;
}

// Creates the missing ancestors of `path`; returns them, the deepest first.
std::vector<std::string> CreateParents(const std::string& path) {
  std::vector<std::string> created;
  fs::path parent = fs::path(path).parent_path();
  std::vector<fs::path> missing;
  std::error_code error;
  for (fs::path p = parent; !p.empty() && !fs::exists(p, error); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (::mkdir(it->c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error("cannot create the folder '" + it->string() + "' for '" + path +
                               "': " + std::strerror(errno));
    }
    created.insert(created.begin(), it->string());
  }
  return created;
}

// The process id the lock file names, or "another process" if it names none yet.
std::string HolderOf(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string text = n > 0 ? std::string(buffer, static_cast<size_t>(n)) : std::string();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  return digits ? "process " + text : std::string("another process");
}

}  // namespace

OutputLock::OutputLock(const std::string& folder) : folder_(FolderName(folder)), lock_file_(folder_ + ".lock") {
  created_parents_ = CreateParents(lock_file_);
  while (true) {
    const int fd = ::open(lock_file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      const std::string reason = std::strerror(errno);
      RemoveCreatedParents();
      throw std::runtime_error("cannot create the lock file '" + lock_file_ + "': " + reason);
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int code = errno;
      const std::string holder = HolderOf(fd);
      ::close(fd);
      RemoveCreatedParents();
      if (code == EWOULDBLOCK) {
        throw std::runtime_error("the output folder '" + folder_ + "' is in use by " + holder + " (lock file '" +
                                 lock_file_ + "'); wait for it to end or choose another folder");
      }
      throw std::runtime_error("cannot lock '" + lock_file_ + "': " + std::strerror(code));
    }
    // The owner before us removes the file while holding the lock: then we locked a
    // file that no longer has this name, and try again with the current one.
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_file_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const std::string reason = std::strerror(errno);
    ::unlink(lock_file_.c_str());
    ::close(fd_);
    RemoveCreatedParents();
    throw std::runtime_error("cannot write the lock file '" + lock_file_ + "': " + reason);
  }
}

OutputLock::~OutputLock() {
  ::unlink(lock_file_.c_str());  // while holding the lock (see the constructor)
  ::close(fd_);
  RemoveCreatedParents();
}

void OutputLock::RemoveCreatedParents() const {
  for (const std::string& folder : created_parents_) {
    if (::rmdir(folder.c_str()) != 0) break;  // not empty: it holds results
  }
}

}  // namespace safedock
