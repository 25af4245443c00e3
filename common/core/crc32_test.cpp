#include "core/crc32.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

using swap::core::crc32;

namespace {

// The definition, one bit at a time.
uint32_t bitwiseCrc32(const uint8_t* data, size_t size) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

}  // namespace

TEST(Crc32, StandardCheckValue) {
  const std::string check = "123456789";  // the catalogue's check input for CRC-32/ISO-HDLC
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(check.data()), check.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(Crc32, MatchesTheBitwiseDefinitionAtEveryLengthAndAlignment) {
  std::mt19937 rng(7);
  std::vector<uint8_t> bytes(4096 + 16);
  for (auto& b : bytes) b = static_cast<uint8_t>(rng());
  for (size_t offset = 0; offset < 8; ++offset) {
    for (size_t size : {size_t(1), size_t(7), size_t(8), size_t(9), size_t(63), size_t(64), size_t(4096)}) {
      EXPECT_EQ(crc32(bytes.data() + offset, size), bitwiseCrc32(bytes.data() + offset, size))
          << "offset " << offset << ", " << size << " bytes";
    }
  }
}
