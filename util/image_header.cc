#include "util/image_header.h"

#include <cstring>

namespace mvrp {

bool DeclaredImageSize(const unsigned char* b, size_t n, std::uint64_t* w, std::uint64_t* h) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto be32 = [&](size_t i) {
    return std::uint64_t(b[i]) << 24 | std::uint64_t(b[i + 1]) << 16 | b[i + 2] << 8 | b[i + 3];
  };
  if (n >= 24 && std::memcmp(b, kPng, 8) == 0 && std::memcmp(b + 12, "IHDR", 4) == 0) {
    *w = be32(16);
    *h = be32(20);
    return true;
  }
  if (n < 4 || b[0] != 0xff || b[1] != 0xd8) return false;
  size_t i = 2;  // JPEG: walk the marker segments to the first start-of-frame
  while (i + 4 <= n) {
    if (b[i] != 0xff) return false;
    const unsigned char m = b[i + 1];
    if (m == 0xff) {  // fill byte
      ++i;
      continue;
    }
    const size_t len = size_t(b[i + 2]) << 8 | b[i + 3];
    if (len < 2) return false;
    if (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc) {
      if (i + 9 > n) return false;
      *h = size_t(b[i + 5]) << 8 | b[i + 6];
      *w = size_t(b[i + 7]) << 8 | b[i + 8];
      return true;
    }
    i += 2 + len;
  }
  return false;
}

}  // namespace mvrp
