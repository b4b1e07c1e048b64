#pragma once
/// @file
/// Crc32: the CRC-32 checksum of a byte string (IEEE 802.3, as zlib and PNG).

#include <cstdint>
#include <string_view>

namespace safedock {

/// The CRC-32 of `bytes`: reflected polynomial 0xEDB88320, initial value 0xFFFFFFFF,
/// final exclusive-or 0xFFFFFFFF (zlib's crc32). Crc32("123456789") = 0xCBF43926.
std::uint32_t Crc32(std::string_view bytes);

/// Continues a CRC-32: Crc32Update(Crc32(a), b) == Crc32(a + b); Crc32Update(0, a) == Crc32(a).
std::uint32_t Crc32Update(std::uint32_t crc, std::string_view bytes);

}  // namespace safedock
