#include "seampath/geometry_json/json_codec.hpp"

#include <cmath>
#include <sstream>

namespace seampath::geom {

namespace {

using nlohmann::json;

// Enough digits to tell 1.0000011 from 1, without the noise of max_digits10.
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string join(std::string_view base, std::string_view token) {
  std::string p(base);
  p += '/';
  p += token;
  return p;
}

std::string join(std::string_view base, std::size_t index) {
  return join(base, std::to_string(index));
}

tl::unexpected<FieldError> fail(std::string pointer, std::string message) {
  return tl::unexpected(FieldError{std::move(pointer), std::move(message)});
}

// A JSON array of exactly N finite numbers.
template <int N>
Decoded<Eigen::Matrix<double, N, 1>> decode_numbers(const json& j, std::string_view base) {
  const std::string what = "must be an array of " + std::to_string(N) + " numbers";
  if (!j.is_array()) return fail(std::string(base), what + " (got " + j.type_name() + ")");
  if (j.size() != static_cast<std::size_t>(N)) {
    return fail(std::string(base), what + " (got " + std::to_string(j.size()) + " elements)");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    const auto k = static_cast<std::size_t>(i);
    auto x = decode_finite_number(j[k], join(base, k));
    if (!x) return tl::unexpected(std::move(x.error()));
    v[i] = *x;
  }
  return v;
}

// The member `key` of object j, decoded by `decode` under pointer base/key.
template <class Decoder>
auto decode_member(const json& j, std::string_view base, std::string_view key, Decoder decode)
    -> decltype(decode(j, base)) {
  const std::string pointer = join(base, key);
  const auto it = j.find(key);
  if (it == j.end()) return fail(pointer, "is required");
  return decode(*it, pointer);
}

}  // namespace

Decoded<double> decode_finite_number(const json& j, std::string_view base) {
  if (!j.is_number()) {
    return fail(std::string(base), std::string("must be a number (got ") + j.type_name() + ")");
  }
  const double v = j.get<double>();
  // JSON text cannot hold NaN or inf, but a json built in code (or a float overflow) can.
  if (!std::isfinite(v)) return fail(std::string(base), "must be a finite number (got " + fmt(v) + ")");
  return v;
}

Decoded<Vec3> decode_point(const json& j, std::string_view base) {
  return decode_numbers<3>(j, base);
}

Decoded<Eigen::Quaterniond> decode_quaternion(const json& j, std::string_view base) {
  auto v = decode_numbers<4>(j, base);
  if (!v) return tl::unexpected(std::move(v.error()));
  const Eigen::Quaterniond q((*v)[0], (*v)[1], (*v)[2], (*v)[3]);  // w, x, y, z
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= kUnitQuaternionTolerance)) {
    return fail(std::string(base), "quaternion must have unit norm (|q| = " + fmt(norm) + ")");
  }
  return q;
}

Decoded<Pose> decode_pose(const json& j, std::string_view base) {
  if (!j.is_object()) {
    return fail(std::string(base), std::string("must be an object with \"position\" and "
                                               "\"quaternion\" (got ") + j.type_name() + ")");
  }
  auto position = decode_member(j, base, "position", decode_point);
  if (!position) return tl::unexpected(std::move(position.error()));
  auto rotation = decode_member(j, base, "quaternion", decode_quaternion);
  if (!rotation) return tl::unexpected(std::move(rotation.error()));
  return Pose{*position, *rotation};
}

Decoded<Eigen::Isometry3d> decode_pose_isometry(const json& j, std::string_view base) {
  return decode_pose(j, base).map([](const Pose& p) { return p.to_isometry(); });
}

Decoded<Eigen::Isometry3d> decode_transform(const json& j, std::string_view base) {
  if (!j.is_array() || j.size() != 4) {
    const std::string got = j.is_array() ? std::to_string(j.size()) + " rows" : j.type_name();
    return fail(std::string(base), "must be an array of 4 rows of 4 numbers (got " + got + ")");
  }
  Eigen::Matrix4d m;
  for (std::size_t r = 0; r < 4; ++r) {
    auto row = decode_numbers<4>(j[r], join(base, r));
    if (!row) return tl::unexpected(std::move(row.error()));
    m.row(static_cast<Eigen::Index>(r)) = row->transpose();
  }

  const Eigen::RowVector4d last = m.row(3);
  if (!((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= kLastRowTolerance)) {
    return fail(join(base, std::size_t{3}),
                "last row must be [0, 0, 0, 1] (got [" + fmt(last[0]) + ", " + fmt(last[1]) +
                    ", " + fmt(last[2]) + ", " + fmt(last[3]) + "])");
  }

  // The rotation block spans rows 0-2, so the error points at the whole matrix.
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= kOrthonormalTolerance)) {
    return fail(std::string(base),
                "rotation block must be orthonormal (max |R^T R - I| = " + fmt(off) + ")");
  }
  if (R.determinant() < 0.0) {
    return fail(std::string(base), "rotation block must have determinant +1 (got a reflection)");
  }

  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

Decoded<Aabb> decode_aabb(const json& j, std::string_view base) {
  if (!j.is_object()) {
    return fail(std::string(base),
                std::string("must be an object with \"min\" and \"max\" (got ") + j.type_name() + ")");
  }
  auto min = decode_member(j, base, "min", decode_point);
  if (!min) return tl::unexpected(std::move(min.error()));
  auto max = decode_member(j, base, "max", decode_point);
  if (!max) return tl::unexpected(std::move(max.error()));
  for (std::size_t i = 0; i < 3; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if ((*max)[k] < (*min)[k]) {
      return fail(join(join(base, "max"), i), "max must not be below min (" + fmt((*max)[k]) +
                                                  " < " + fmt((*min)[k]) + ")");
    }
  }
  return Aabb{*min, *max};
}

json encode_point(const Vec3& p) { return json::array({p.x(), p.y(), p.z()}); }

json encode_quaternion(const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond c = canonical_sign(q);
  return json::array({c.w(), c.x(), c.y(), c.z()});
}

json encode_pose(const Pose& pose) {
  return json{{"position", encode_point(pose.position)},
              {"quaternion", encode_quaternion(pose.rotation)}};
}

json encode_pose(const Eigen::Isometry3d& T) { return encode_pose(Pose::from_isometry(T)); }

json encode_transform(const Eigen::Isometry3d& T) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < 3; ++r) {
    rows.push_back(json::array({T(r, 0), T(r, 1), T(r, 2), T(r, 3)}));
  }
  rows.push_back(json::array({0.0, 0.0, 0.0, 1.0}));  // exact, whatever rounding T carries
  return rows;
}

json encode_aabb(const Aabb& box) {
  return json{{"min", encode_point(box.min)}, {"max", encode_point(box.max)}};
}

}  // namespace seampath::geom
