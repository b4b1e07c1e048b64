#pragma once
/// @file
/// WriteFileAtomically: results appear whole or not at all.

#include <string>

namespace safedock {

/// Writes `contents` to `path` through a temporary file in the same folder: write,
/// fsync the file, rename it to `path`, fsync the folder. A reader never sees a
/// half-written file, and after a crash the file is the old or the new one. Throws
/// std::runtime_error with the path and the system's reason on failure (and removes
/// the temporary file).
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace safedock
