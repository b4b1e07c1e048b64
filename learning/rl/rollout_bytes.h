#pragma once
/// @file
/// Rollouts and episode records as exact bytes: what the processes of one training exchange.

#include <string>
#include <string_view>
#include <vector>

#include "safedock/learning/rl/rollout_collector.h"

namespace safedock::rl {

/// `rollout` as bytes: every number of its batch, transitions, raw observations and
/// episodes, doubles as their 64 bits, little-endian fixed widths (ranks of one job
/// agree whatever their byte order).
std::string EncodeRollout(const Rollout& rollout);
/// The rollout EncodeRollout wrote, equal to it bit for bit. Throws
/// std::invalid_argument for bytes it did not write (wrong tag, inconsistent sizes,
/// truncated, trailing bytes).
Rollout DecodeRollout(std::string_view bytes);

/// `records` as bytes (as EncodeRollout does for its episodes).
std::string EncodeEpisodeRecords(const std::vector<EpisodeRecord>& records);
/// The records EncodeEpisodeRecords wrote. Throws std::invalid_argument as DecodeRollout.
std::vector<EpisodeRecord> DecodeEpisodeRecords(std::string_view bytes);

/// The rollout of one collector over all environments from the rollouts of the
/// contiguous shares that `parts` collected (in the order of their environments, as
/// VectorRolloutCollector's first_environment numbers them): the samples concatenated
/// (environment by environment), the episodes in the order one collector lists them
/// (by end_step, then environment). Throws std::invalid_argument if the parts'
/// observation or action sizes differ.
void MergeRollouts(const std::vector<Rollout>& parts, Rollout* merged);

}  // namespace safedock::rl
