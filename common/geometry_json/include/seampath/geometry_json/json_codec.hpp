#pragma once
// JSON forms of the geometry types (DESIGN.md §2):
//   point      [x, y, z]
//   quaternion [w, x, y, z]                       (ABB order, w first, unit norm)
//   pose       {"position": [x,y,z], "quaternion": [w,x,y,z]}
//   transform  [[r00,r01,r02,tx],[r10,r11,r12,ty],[r20,r21,r22,tz],[0,0,0,1]]   (row-major)
//   aabb       {"min": [x,y,z], "max": [x,y,z]}
//
// Decoders validate strictly and never repair input (a non-unit quaternion is an error, not
// something to normalise behind the caller's back). An error names the offending value by a
// JSON Pointer (RFC 6901): `base` + the path inside the decoded value, so a caller decoding
// body["scans"][0]["robot_pose"] passes base "/scans/0/robot_pose" and gets e.g.
// "/scans/0/robot_pose/quaternion". `base` must already be an escaped pointer ("" = the root);
// nlohmann::json::json_pointer{...}.to_string() builds one. Members not listed above are ignored
// (request schemas decide about extra members). Encoders write quaternions with w >= 0.

#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <tl/expected.hpp>

#include "seampath/json/field_error.hpp"

#include "seampath/geometry/types.hpp"

namespace seampath::geom {

// One invalid field, ready for RFC 9457 `errors: [{"pointer", "message"}]`.
using FieldError = json::FieldError;  // one field-error type for codecs, schemas and problems

template <class T>
using Decoded = tl::expected<T, FieldError>;

// Tolerances of the checks, public so that docs and tests quote the same numbers.
inline constexpr double kUnitQuaternionTolerance = 1e-6;  // | |q| - 1 |
inline constexpr double kOrthonormalTolerance = 1e-6;     // max |R^T R - I|
inline constexpr double kLastRowTolerance = 1e-9;         // max |row 3 - [0,0,0,1]|

[[nodiscard]] Decoded<double> decode_finite_number(const nlohmann::json& j,
                                                   std::string_view base = "");
[[nodiscard]] Decoded<Vec3> decode_point(const nlohmann::json& j, std::string_view base = "");
[[nodiscard]] Decoded<Eigen::Quaterniond> decode_quaternion(const nlohmann::json& j,
                                                            std::string_view base = "");
[[nodiscard]] Decoded<Pose> decode_pose(const nlohmann::json& j, std::string_view base = "");
// A pose given in pose form, as the rigid transform it denotes (e.g. robot_pose = T_base_tool).
[[nodiscard]] Decoded<Eigen::Isometry3d> decode_pose_isometry(const nlohmann::json& j,
                                                              std::string_view base = "");
// A rigid transform given as a 4x4 row-major matrix.
[[nodiscard]] Decoded<Eigen::Isometry3d> decode_transform(const nlohmann::json& j,
                                                          std::string_view base = "");
[[nodiscard]] Decoded<Aabb> decode_aabb(const nlohmann::json& j, std::string_view base = "");

[[nodiscard]] nlohmann::json encode_point(const Vec3& p);
[[nodiscard]] nlohmann::json encode_quaternion(const Eigen::Quaterniond& q);  // w >= 0
[[nodiscard]] nlohmann::json encode_pose(const Pose& pose);
[[nodiscard]] nlohmann::json encode_pose(const Eigen::Isometry3d& T);  // pose form
[[nodiscard]] nlohmann::json encode_transform(const Eigen::Isometry3d& T);  // 4x4 form
// Precondition: !box.empty() (an empty box has infinite corners, which JSON cannot carry).
[[nodiscard]] nlohmann::json encode_aabb(const Aabb& box);

}  // namespace seampath::geom
