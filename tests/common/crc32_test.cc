#include "safedock/common/crc32.h"

#include <string>

#include <catch2/catch.hpp>

namespace safedock {
namespace {

TEST_CASE("Crc32 gives the published check values of CRC-32 (IEEE 802.3, zlib)") {
  CHECK(Crc32("123456789") == 0xCBF43926u);  // the catalogue's check value
  CHECK(Crc32("") == 0u);
  CHECK(Crc32("The quick brown fox jumps over the lazy dog") == 0x414FA339u);
  std::string all_bytes;
  for (int b = 0; b < 256; ++b) all_bytes += static_cast<char>(b);
  CHECK(Crc32(all_bytes) == 0x29058C73u);  // zlib.crc32(bytes(range(256)))
}

TEST_CASE("Crc32Update continues a checksum across pieces") {
  const std::string text = "123456789";
  for (size_t cut = 0; cut <= text.size(); ++cut) {
    CHECK(Crc32Update(Crc32(text.substr(0, cut)), text.substr(cut)) == 0xCBF43926u);
  }
}

}  // namespace
}  // namespace safedock
