// CRC-32C (Castagnoli): checksums of capture records, weight blobs and TensorBoard records.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fishrl {

// crc32c("123456789") == 0xE3069283.
uint32_t crc32c(const void* data, size_t n, uint32_t crc = 0);
inline uint32_t crc32c(std::string_view s) { return crc32c(s.data(), s.size()); }

// TFRecord's masked form, so a CRC over data that holds CRCs stays well distributed.
inline uint32_t crc32c_masked(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + 0xa282ead8u; }

}  // namespace fishrl
