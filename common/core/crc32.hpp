// CRC-32 (IEEE 802.3, the polynomial of zlib and PNG): the checksum of every persisted record.
#pragma once

#include <cstddef>
#include <cstdint>

namespace swap::core {

/// CRC-32 of a byte range, eight bytes per step (slicing-by-8): checkpoints of tens of
/// megabytes are checked in milliseconds, not the tenths of a second a bit loop takes.
uint32_t crc32(const uint8_t* data, size_t size);

}  // namespace swap::core
