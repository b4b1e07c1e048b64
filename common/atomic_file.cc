#include "safedock/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "safedock/common/internal/process.h"

namespace safedock {

namespace {

// Makes the rename durable: fsync the folder holding `path` (its entry for the new
// name). A file system that cannot sync folders (EINVAL) has nothing to make durable.
void SyncFolderOf(const std::string& path) {
  const std::string::size_type slash = path.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    throw std::runtime_error("cannot open the folder '" + folder + "' of '" + path + "' to sync it: " +
                             std::strerror(errno));
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error("cannot sync the folder '" + folder + "' of '" + path + "': " + reason);
  }
  ::close(fd);
}

// For a temporary file name of WriteFileAtomically: its writer's pid, 0 for the
// older form without one (".ckpt.tmp.XXXXXX"); nothing for any other name.
std::optional<long> TemporaryWriter(const std::string& name) {
  const std::string::size_type at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return std::nullopt;
  const std::string tail = name.substr(at + 5);
  auto is_random = [](const std::string& s) {
    return s.size() == 6 && s.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789") ==
                                std::string::npos;
  };
  const std::string::size_type dot = tail.find('.');
  if (dot != std::string::npos && dot > 0 && dot <= 9 && is_random(tail.substr(dot + 1)) &&
      tail.find_first_not_of("0123456789") == dot) {
    return std::stol(tail.substr(0, dot));
  }
  const bool checkpoint = at >= 5 && name.compare(at - 5, 5, ".ckpt") == 0;
  if (checkpoint && is_random(tail)) return 0;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> RemoveStaleTemporaryFiles(const std::string& folder) {
  namespace fs = std::filesystem;
  std::vector<std::string> removed;
  std::error_code error;
  if (!fs::is_directory(folder, error)) return removed;
  fs::recursive_directory_iterator it(folder, fs::directory_options::skip_permission_denied, error), end;
  if (error) throw std::runtime_error("cannot list '" + folder + "': " + error.message());
  for (; it != end; it.increment(error)) {
    if (error) throw std::runtime_error("cannot list '" + folder + "': " + error.message());
    if (!it->is_regular_file(error)) continue;
    const std::optional<long> writer = TemporaryWriter(it->path().filename().string());
    if (!writer || internal::IsProcessRunning(*writer)) continue;
    const std::string path = it->path().string();
    if (::unlink(path.c_str()) != 0) {
      throw std::runtime_error("cannot remove the stale temporary file '" + path + "': " + std::strerror(errno));
    }
    removed.push_back(path);
  }
  return removed;
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  std::string tmpl = path + ".tmp." + std::to_string(::getpid()) + ".XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for '" + path + "': " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(name.data());
    throw std::runtime_error(std::string("cannot ") + what + " '" + path + "': " + reason);
  };
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    written += static_cast<size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("set the permissions of");
  if (::fsync(fd) != 0) fail("sync");
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(name.data());
    throw std::runtime_error("cannot close '" + path + "': " + reason);
  }
  if (std::rename(name.data(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(name.data());
    throw std::runtime_error("cannot rename the temporary file to '" + path + "': " + reason);
  }
  SyncFolderOf(path);
}

}  // namespace safedock
