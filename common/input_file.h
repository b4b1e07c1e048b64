#pragma once
/// @file
/// The check shared by the readers of input files.

#include <sys/stat.h>

#include <stdexcept>
#include <string>

namespace safedock {

/// Throws std::invalid_argument "<what> '<path>' is a directory|a FIFO (named
/// pipe)|a device|a socket, expected a file" if `path` (symbolic links
/// followed) names anything but a regular file: an std::ifstream reads a directory as
/// empty and blocks for ever on a FIFO nobody writes. A path that does not exist
/// passes: the reader's open then fails with its own message.
inline void RequireRegularFile(const std::string& path, const std::string& what) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0 || S_ISREG(info.st_mode)) return;
  const char* kind = S_ISDIR(info.st_mode)                               ? "a directory"
                     : S_ISFIFO(info.st_mode)                            ? "a FIFO (named pipe)"
                     : S_ISCHR(info.st_mode) || S_ISBLK(info.st_mode)    ? "a device"
                     : S_ISSOCK(info.st_mode)                            ? "a socket"
                                                                         : "not a regular file";
  throw std::invalid_argument(what + " '" + path + "' is " + kind + ", expected a file");
}

}  // namespace safedock
