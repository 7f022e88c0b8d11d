// The size a PNG or JPEG header declares, read before decoding so that a small file cannot make
// the decoder allocate gigabytes (glTF textures, `mvrp run --images` frames).
#pragma once

#include <cstddef>
#include <cstdint>

namespace mvrp {

// *w x *h from the PNG IHDR chunk or the first JPEG start-of-frame; false when the bytes are
// neither (or the header is cut short).
bool DeclaredImageSize(const unsigned char* b, size_t n, std::uint64_t* w, std::uint64_t* h);

}  // namespace mvrp
