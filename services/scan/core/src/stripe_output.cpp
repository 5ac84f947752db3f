// Decoder input and output helpers: image reading, grid meshing, transform to the base frame.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "grid_triangles.hpp"
#include "stripe_internal.hpp"

namespace seampath::scan {

GreyImage GreyImage::from_u8(int width, int height, std::span<const std::uint8_t> pixels) {
  GreyImage g;
  g.width = width, g.height = height, g.max_level = 255;
  g.data.assign(pixels.begin(), pixels.end());
  return g;
}

tl::expected<GreyImage, DecodeError> read_image(std::span<const std::uint8_t> bytes) {
  cv::Mat m;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<std::uint8_t*>(bytes.data()));
    m = cv::imdecode(buf, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    return tl::unexpected(DecodeError{DecodeErrorCode::unreadable_image, e.what()});
  }
  if (m.empty()) return tl::unexpected(DecodeError{DecodeErrorCode::unreadable_image, "not a readable image"});
  if (m.depth() != CV_8U && m.depth() != CV_16U) {
    return tl::unexpected(DecodeError{DecodeErrorCode::unreadable_image, "only 8- and 16-bit images are accepted"});
  }
  if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
  else if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2GRAY);
  else if (m.channels() != 1) return tl::unexpected(DecodeError{DecodeErrorCode::unreadable_image, "unsupported channel count"});
  GreyImage g;
  if (m.depth() == CV_8U) {
    g.max_level = 255;
  } else {
    double lo = 0, hi = 0;
    cv::minMaxLoc(m, &lo, &hi);
    g.max_level = static_cast<int>(hi);
  }
  m.convertTo(m, CV_16U);  // 8-bit keeps its values (0–255); the thresholds are in grey levels
  g.width = m.cols, g.height = m.rows;
  g.data.resize(std::size_t(m.cols) * std::size_t(m.rows));
  for (int r = 0; r < m.rows; ++r) {
    const auto* row = m.ptr<std::uint16_t>(r);
    std::copy(row, row + m.cols, g.data.begin() + std::ptrdiff_t(r) * m.cols);
  }
  return g;
}

geom::TriangleMesh grid_mesh(const DecodedScan& scan, const Calibration& c, double max_jump_mm) {
  geom::TriangleMesh mesh;
  mesh.vertices.reserve(scan.points.size());
  std::vector<double> depth;  // d = Dp − x, along the camera's axis
  depth.reserve(scan.points.size());
  for (const auto& p : scan.points) {
    mesh.vertices.push_back(p.p_S);
    depth.push_back(c.Dp - p.p_S.x());
  }
  mesh.triangles = detail::grid_triangles(scan.grid_stripes, scan.grid_width, scan.grid, depth, max_jump_mm);
  geom::update_face_normals(mesh);
  return mesh;
}

std::vector<geom::Vec3> to_base(const DecodedScan& scan, const Eigen::Isometry3d& T_base_S) {
  std::vector<geom::Vec3> out;
  out.reserve(scan.points.size());
  for (const auto& p : scan.points) out.push_back(T_base_S * p.p_S);
  return out;
}

}  // namespace seampath::scan
