#include "seampath/imaging/png.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace seampath::imaging {
namespace {

std::string encode(const cv::Mat& image) {
  std::vector<unsigned char> png;
  cv::imencode(".png", image, png);
  return std::string(png.begin(), png.end());
}

template <class T>
std::string depth_png(int width, int height, std::span<const T> depth_mm) {
  cv::Mat image(height, width, CV_16UC1);
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const double d = depth_mm[static_cast<std::size_t>(r) * width + c];
      image.at<std::uint16_t>(r, c) = std::isfinite(d) ? static_cast<std::uint16_t>(std::clamp(d * 10.0, 1.0, 65535.0)) : 0;
    }
  }
  return encode(image);
}

}  // namespace

std::string encode_grey8_png(int width, int height, std::span<const std::uint8_t> pixels) {
  return encode(cv::Mat(height, width, CV_8UC1, const_cast<std::uint8_t*>(pixels.data())));
}

std::string encode_depth_png(int width, int height, std::span<const float> depth_mm) {
  return depth_png(width, height, depth_mm);
}

std::string encode_depth_png(int width, int height, std::span<const double> depth_mm) {
  return depth_png(width, height, depth_mm);
}

}  // namespace seampath::imaging
