#pragma once
/// @file
/// The funnel controller's safety layers: the paper's dwell-time funnel, and the
/// funnel always on.

namespace safedock {

class SafetyLayerRegistry;

/// The paper's filter, the default: FunnelController (u_funnel, |e1|, |e2|), weighted
/// by DwellTimeActivation's alpha (on where |e2| >= lambda, held for the dwell time),
/// u = alpha u_funnel + u_rl. Settings: none of its own (the scenario's `activation`
/// map holds lambda and the dwell time, `funnel.phi` the funnel).
inline constexpr char kDwellTimeFunnelName[] = "dwell_time_funnel";
/// The funnel controller always on: alpha = 1.
inline constexpr char kFunnelAlwaysOnName[] = "funnel";

/// Registers both (SafetyLayerRegistry's built-ins).
void RegisterFunnelLayers(SafetyLayerRegistry& registry);

}  // namespace safedock
