#include "safedock/common/crc32.h"

#include <array>

namespace safedock {

namespace {

// table[b] = the CRC register after shifting the byte b through it (8 steps of the
// reflected polynomial).
constexpr std::array<std::uint32_t, 256> MakeTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t r = b;
    for (int k = 0; k < 8; ++k) r = (r & 1u) != 0 ? (r >> 1) ^ 0xEDB88320u : r >> 1;
    table[b] = r;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kTable = MakeTable();

}  // namespace

std::uint32_t Crc32Update(std::uint32_t crc, std::string_view bytes) {
  std::uint32_t r = ~crc;
  for (const char ch : bytes) r = kTable[(r ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (r >> 8);
  return ~r;
}

std::uint32_t Crc32(std::string_view bytes) { return Crc32Update(0, bytes); }

}  // namespace safedock
