#pragma once
/// @file
/// The unguarded loop as a safety layer: u = u_rl (the paper's pure RL).

namespace safedock {

class SafetyLayerRegistry;

/// The name of the layer that lets u_rl through unchanged: no guarantee, no
/// interventions; the loop's FunnelMonitor still measures the error and detects
/// the exit (the training config's exit test).
inline constexpr char kNoSafetyFilterName[] = "none";

/// Registers it (SafetyLayerRegistry's built-ins).
void RegisterNoSafetyLayer(SafetyLayerRegistry& registry);

}  // namespace safedock
