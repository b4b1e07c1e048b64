#pragma once
/// @file
/// `safedock check-high-gain`: the seed's grid check of the high-gain property.

namespace safedock::apps {

/// Runs the check with `points` grid points per axis; prints the minima and where
/// they occur; returns 0 if all are positive, 1 otherwise.
int RunCheckHighGain(int points);

}  // namespace safedock::apps
