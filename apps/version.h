#pragma once
/// @file
/// `safedock --version`: the version and the options this program was built with.

#include <string>

namespace safedock::apps {

/// "safedock 0.1.0" and one line each for planning, MPI and the SIMD kernels (the
/// sets built in and the one this CPU runs).
std::string VersionText();

}  // namespace safedock::apps
