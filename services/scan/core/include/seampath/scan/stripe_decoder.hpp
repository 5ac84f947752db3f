#pragma once
// Stripe image → points in S (DESIGN.md §4): per-column peak finding with sub-pixel centres,
// linking into segments across columns, indexing (direct, or by connectivity), equation 7.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"
#include "seampath/scan/organised_mesh.hpp"
#include "seampath/scan/scanner_model.hpp"

namespace seampath::scan {

// Grey image, row-major. 8-bit input is widened; 16-bit keeps its full range.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> data;
  // An upper bound of the values in data (255 for 8-bit sources, the image's maximum for 16-bit
  // ones): sizes the decoder's lookup tables, so that it need not scan the image for it.
  int max_level = 65535;
  static GreyImage from_u8(int width, int height, std::span<const std::uint8_t> pixels);
};

enum class DecodeErrorCode { size_mismatch, no_stripes, bad_calibration, unreadable_image };
struct DecodeError {
  DecodeErrorCode code;
  std::string message;
};

// PNG/TIFF (or anything OpenCV reads) from memory: 8/16-bit grey, colour converted to grey.
tl::expected<GreyImage, DecodeError> read_image(std::span<const std::uint8_t> bytes);

struct DecodeOptions {
  // Detection, per column: a local maximum counts where (value − local background) >
  // max(min_contrast, k_noise·σ). The background is the mean of the two samples half a stripe
  // pitch above and below (between stripes); σ is the image noise, estimated as the median of
  // horizontal neighbour differences (stripes run across the image, so those are mostly noise).
  // Centre: 3-point Gaussian fit, i.e. a parabola through ln(value − background) at rows r−1,
  // r, r+1 (exact for a sampled Gaussian), offset δ = ½(ln f₋ − ln f₊)/(ln f₋ − 2 ln f₀ + ln f₊).
  double min_contrast = 20.0;  // in the image's grey levels
  double k_noise = 6.0;
  // Shape check of each peak: the log-parabola through rows r−1, r, r+1 must predict the samples
  // at r ± 2 within fit_residual_noise·σ + 1 + fit_residual_rel·peak (grey levels), else the peak
  // is cut by an edge or merged with another and its centre would be biased.
  double fit_residual_noise = 3.0;
  double fit_residual_rel = 0.15;
  // A peak's fitted σ must lie within [width_ratio, 1/width_ratio] × the median σ of all peaks.
  double width_ratio = 0.7;
  double link_tolerance_px = 1.5;   // max row jump between a centre and its neighbour column's
  // Once a segment has a slope: max distance of the next centre from the extrapolated row.
  double link_prediction_tolerance_px = 0.5;
  // ... or this many standard deviations of the two centres' difference, if larger (noisy images).
  double link_prediction_sigmas = 5.0;
  // A segment continues across up to this many columns without a centre (dropped by the checks).
  int max_link_gap_columns = 2;
  int min_segment_length = 8;       // shorter segments are rejected (noise, glints)
  int trim_segment_ends = 2;        // centres this close to a segment's end are not triangulated
  int min_link_votes = 5;           // columns that must agree before two segments are stacked
  double neighbour_gap_tolerance = 0.2;  // |gap/pitch − 1| for vertically adjacent stripes
};

struct DecodedPoint {
  geom::Vec3 p_S;
  int stripe = 0;   // light-plane index n
  float row = 0;    // sub-pixel centre row
  int col = 0;
};

struct DecodedScan {
  std::vector<DecodedPoint> points;
  int stripes_found = 0;       // indexed segments
  int segments_rejected = 0;   // ambiguous, conflicting or too short
  int links_dropped = 0;       // links not taken: stacked segments contradicting stronger links, a stripe's pieces
                               // past the depth range's edge with different indices (one side rejected)
  int centres_rejected = 0;    // centres on rejected segments
  int empty_columns = 0;       // columns without any decoded point
  // Organised grid: grid[(n − n_min)·width + col] = index into points, or −1.
  int grid_stripes = 0, grid_width = 0;
  std::vector<std::int32_t> grid;
  // Time split in milliseconds (filled always; cheap).
  double ms_centres = 0, ms_indexing = 0, ms_triangulation = 0;
};

tl::expected<DecodedScan, DecodeError> decode(const GreyImage& img, const Calibration& calib,
                                              const DecodeOptions& opt = {});

// Triangles between neighbouring stripes and columns of the grid; a triangle is left out where
// two of its corners differ in depth (d = Dp − x) by more than max_jump_mm (the rule
// organised_mesh shares).
geom::TriangleMesh grid_mesh(const DecodedScan& scan, const Calibration& calib, double max_jump_mm = kDefaultMaxDepthJumpMm);

// p_base = T_base_S · p_S for every decoded point (T_base_S = robot_pose · hand_eye).
std::vector<geom::Vec3> to_base(const DecodedScan& scan, const Eigen::Isometry3d& T_base_S);

}  // namespace seampath::scan

namespace seampath::scan {
// Unit normals in S from the organised grid: the cross product of the along-stripe and the
// across-stripe neighbour differences, facing the camera centre (Dp, 0, Ds). k-NN PCA fails on
// stripe data, whose nearest neighbours all lie on one stripe (a line). Points without neighbours
// both ways get the direction towards the camera.
std::vector<geom::Vec3> grid_normals(const DecodedScan& scan, const Calibration& calib);
}  // namespace seampath::scan
