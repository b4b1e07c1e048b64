#pragma once
/// @file
/// `safedock check-high-gain`: the paper's grid check of the high-gain property.

namespace safedock::apps {

class CommandRegistry;

/// Runs the check with `points` grid points per axis; prints the minima and where
/// they occur; returns 0 if all are positive, 3 (a negative result, said on stderr)
/// otherwise. Throws UsageError for `points` out of range.
int RunCheckHighGain(int points);

/// Adds `safedock check-high-gain` to `registry`.
void AddCheckHighGainCommand(CommandRegistry& registry);

}  // namespace safedock::apps
