#pragma once
// PNG artifacts the services write for the HMI (OpenCV stays inside the .cpp).
#include <cstdint>
#include <span>
#include <string>

namespace seampath::imaging {

// 8-bit grey, row-major width × height.
std::string encode_grey8_png(int width, int height, std::span<const std::uint8_t> pixels);
// 16-bit grey depth image: value = depth in 0.1 mm (clamped to 1…65535), 0 where not finite.
std::string encode_depth_png(int width, int height, std::span<const float> depth_mm);
std::string encode_depth_png(int width, int height, std::span<const double> depth_mm);

}  // namespace seampath::imaging
