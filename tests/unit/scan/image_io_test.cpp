// scan::read_image on the inputs issue 4 names: 8- and 16-bit grey PNG, colour PNG (to grey),
// TIFF, and corrupt bytes. Images are written with cv::imencode here and the pixels compared with
// what was written (colour: against the ITU-R BT.601 luma weights, computed here).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "seampath/scan/stripe_decoder.hpp"

namespace seampath::scan {
namespace {

std::vector<std::uint8_t> encode(const cv::Mat& m, const std::string& ext) {
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, m, bytes)) << ext;
  return bytes;
}

// A 7 × 5 ramp (odd sizes catch row/column mix-ups): value(r, c) = base + step·(r·7 + c).
cv::Mat ramp(int type, int base, int step) {
  cv::Mat m(5, 7, type);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      const int v = base + step * (r * m.cols + c);
      if (type == CV_8UC1) m.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(v);
      else m.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(v);
    }
  return m;
}

void expect_ramp(const GreyImage& g, int base, int step) {
  ASSERT_EQ(g.width, 7);
  ASSERT_EQ(g.height, 5);
  ASSERT_EQ(g.data.size(), 35u);
  for (int i = 0; i < 35; ++i) EXPECT_EQ(g.data[std::size_t(i)], base + step * i) << "pixel " << i;
}

TEST(ImageIo, EightBitGreyPngKeepsItsValues) {
  const auto g = read_image(encode(ramp(CV_8UC1, 3, 7), ".png"));
  ASSERT_TRUE(g.has_value()) << g.error().message;
  expect_ramp(*g, 3, 7);  // 3 … 241
  EXPECT_EQ(g->max_level, 255);
}

TEST(ImageIo, SixteenBitGreyPngKeepsTheFullRange) {
  const auto g = read_image(encode(ramp(CV_16UC1, 500, 1900), ".png"));  // 500 … 65,100
  ASSERT_TRUE(g.has_value()) << g.error().message;
  expect_ramp(*g, 500, 1900);
  EXPECT_EQ(g->max_level, 500 + 1900 * 34);
}

TEST(ImageIo, EightBitTiffKeepsItsValues) {
  const auto g = read_image(encode(ramp(CV_8UC1, 10, 5), ".tiff"));
  ASSERT_TRUE(g.has_value()) << g.error().message;
  expect_ramp(*g, 10, 5);
}

// Colour becomes luma Y = 0.299 R + 0.587 G + 0.114 B (OpenCV rounds in fixed point: ±1).
void expect_luma(const cv::Mat& bgr, const GreyImage& g) {
  ASSERT_EQ(g.width, bgr.cols);
  ASSERT_EQ(g.height, bgr.rows);
  for (int r = 0; r < bgr.rows; ++r)
    for (int c = 0; c < bgr.cols; ++c) {
      const auto* px = bgr.ptr<std::uint8_t>(r) + c * bgr.channels();
      const double y = 0.299 * px[2] + 0.587 * px[1] + 0.114 * px[0];
      EXPECT_NEAR(g.data[std::size_t(r) * std::size_t(bgr.cols) + std::size_t(c)], y, 1.0) << r << "," << c;
    }
}

cv::Mat colours(int channels) {
  cv::Mat m(4, 6, CV_8UC(channels));
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) {
      auto* px = m.ptr<std::uint8_t>(r) + c * channels;
      px[0] = static_cast<std::uint8_t>(40 * c);       // B
      px[1] = static_cast<std::uint8_t>(60 * r + 7);   // G
      px[2] = static_cast<std::uint8_t>(250 - 30 * c); // R
      if (channels == 4) px[3] = 200;                  // alpha is ignored
    }
  return m;
}

TEST(ImageIo, ColourPngBecomesLuma) {
  for (int channels : {3, 4}) {
    const cv::Mat bgr = colours(channels);
    const auto g = read_image(encode(bgr, ".png"));
    ASSERT_TRUE(g.has_value()) << channels << ": " << g.error().message;
    expect_luma(bgr, *g);
  }
}

TEST(ImageIo, TruncatedOrForeignBytesAreUnreadable) {
  cv::Mat noise(64, 64, CV_8UC1);
  cv::randu(noise, 0, 256);  // incompressible, so half the file is half the pixel data
  const auto png = encode(noise, ".png");
  ASSERT_TRUE(read_image(png).has_value());  // the whole file reads
  for (std::size_t keep : {png.size() / 2, std::size_t{40}, std::size_t{8}, std::size_t{0}}) {
    const auto g = read_image({png.data(), keep});
    ASSERT_FALSE(g.has_value()) << keep << " bytes";
    EXPECT_EQ(g.error().code, DecodeErrorCode::unreadable_image);
  }
  const std::vector<std::uint8_t> text(300, 0x11);
  const auto g = read_image(text);
  ASSERT_FALSE(g.has_value());
  EXPECT_EQ(g.error().code, DecodeErrorCode::unreadable_image);
}

}  // namespace
}  // namespace seampath::scan
