#pragma once
/// @file
/// The control barrier function filter as a safety layer (ControlBarrierFilter).

namespace safedock {

class SafetyLayerRegistry;

/// The exponential CBF filter on h = (1 - margin)^2 - phi^2 |e|^2, the explicit ASIF
/// (a closed-form QP on the nominal model). Settings k0, k1, margin
/// (ControlBarrierGains).
inline constexpr char kControlBarrierName[] = "cbf";

/// Registers it (SafetyLayerRegistry's built-ins).
void RegisterControlBarrierLayer(SafetyLayerRegistry& registry);

}  // namespace safedock
