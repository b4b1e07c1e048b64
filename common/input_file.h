#pragma once
/// @file
/// A check shared by the readers of input files.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace safedock {

/// Throws std::invalid_argument "<what> '<path>' is a directory, expected a file" if
/// `path` names a directory (an std::ifstream opens one and reads it as empty).
inline void RequireNotDirectory(const std::string& path, const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw std::invalid_argument(what + " '" + path + "' is a directory, expected a file");
  }
}

}  // namespace safedock
