#pragma once
/// @file
/// Episode results as bytes, exactly: the wire format of a distributed verification
/// (what the ranks of `mpirun safedock verify` exchange).

#include <string>
#include <string_view>
#include <vector>

#include "safedock/diagrams/docking/docking_episode.h"

namespace safedock {

/// `results` as bytes: every field of DockingEpisodeResult, doubles as their 64 bits
/// (NaN payloads and signed zeros kept), strings and vectors with their lengths, the
/// log with its samples. Little-endian fixed widths, so ranks of one job agree.
std::string EncodeEpisodeResults(const std::vector<DockingEpisodeResult>& results);

/// The results EncodeEpisodeResults wrote, equal to them bit for bit. Throws
/// std::invalid_argument for bytes it did not write (wrong tag, truncated, trailing bytes).
std::vector<DockingEpisodeResult> DecodeEpisodeResults(std::string_view bytes);

}  // namespace safedock
