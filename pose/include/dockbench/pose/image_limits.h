// The largest image, and so the largest camera, dockbench accepts: each side
// at most 65535 px (PNG's and JPEG's own limit) and 100 megapixels in all
// (12000 x 8000; a 16-bit BGR frame of that size is 600 MB). A camera model
// is checked against them (camera.h), an image file before it is decoded
// (io/image_io.h).
#pragma once

#include <cstdint>

namespace dockbench {

constexpr int kMaxImageSidePx = 65535;
constexpr std::int64_t kMaxImagePixels = 100'000'000;

}  // namespace dockbench
