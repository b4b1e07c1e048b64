#include "safedock/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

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

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  std::string tmpl = path + ".tmp.XXXXXX";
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
