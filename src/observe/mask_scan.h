// Scanning the rows of masks that are mostly zero (internal to src/observe): a hand's box, a
// frame's skin map.
#pragma once

#include <cstdint>
#include <cstring>

namespace mbtrack::observe_internal {

/// The first x in [x, end) with row[x] != 0, or end; zero bytes are skipped eight at a time.
inline int NextNonzero(const std::uint8_t* row, int x, int end) {
  while (x + 8 <= end) {
    std::uint64_t word;
    std::memcpy(&word, row + x, sizeof word);
    if (word != 0) break;
    x += 8;
  }
  while (x < end && !row[x]) ++x;
  return x;
}

}  // namespace mbtrack::observe_internal
