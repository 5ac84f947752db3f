// Round trip (issue 6): the test parsers read RAPID robtargets, KRL E6POS, FANUC positions and
// the XML/CSV/JSON targets back, and every pose equals the input to 1e-3 mm and 1e-6 rad, for
// random rotations, rotations at and near the ZYX singularity (B = ±90°) and quaternions with
// w < 0 (q ~ -q).
#include <gtest/gtest.h>

#include <random>

#include <nlohmann/json.hpp>

#include "export_fixture.hpp"
#include "program_parsers.hpp"

namespace seampath::programs {
namespace {

using testing::ReadPose;
using testing::rotation_distance;

constexpr double kMmTolerance = 1e-3;
constexpr double kRadTolerance = 1e-6;

struct Expected {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
};

class RoundTrip : public ::testing::Test {
 protected:
  std::mt19937 rng{20261213};

  Eigen::Quaterniond random_rotation() {
    std::normal_distribution<double> n;
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    return q.normalized();
  }
  // Rz(a)·Ry(±90° + δ)·Rx(c): at and next to the singularity, as a quaternion of either sign.
  Eigen::Quaterniond near_singular(double delta) {
    std::uniform_real_distribution<double> angle(-M_PI, M_PI);
    const double b = (std::bernoulli_distribution(0.5)(rng) ? 1 : -1) * M_PI / 2 + delta;
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()));
  }
  geom::Pose random_pose(const Eigen::Quaterniond& q) {
    std::uniform_real_distribution<double> mm(-2000, 2000);
    Eigen::Quaterniond r = q;
    if (std::bernoulli_distribution(0.5)(rng)) r.coeffs() = -r.coeffs();  // the same rotation, w < 0 half the time
    return {Eigen::Vector3d(mm(rng), mm(rng), mm(rng)), r};
  }
};

void expect_same(const std::vector<ReadPose>& read, const std::vector<Expected>& expected, const std::string& what) {
  ASSERT_EQ(read.size(), expected.size()) << what;
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_LT((read[i].position - expected[i].position).norm(), kMmTolerance) << what << " " << read[i].name;
    EXPECT_LT(rotation_distance(read[i].rotation, expected[i].rotation), kRadTolerance)
        << what << " " << read[i].name << "\n" << read[i].rotation << "\nvs\n" << expected[i].rotation;
  }
}

std::vector<ReadPose> read_json_targets(const std::string& text) {
  std::vector<ReadPose> out;
  const nlohmann::json doc = nlohmann::json::parse(text);
  for (const auto& t : doc["targets"]) {
    const auto& p = t["position"];
    const auto& q = t["quaternion"];
    out.push_back({t["name"].get<std::string>(), Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()),
                   testing::quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>())});
  }
  return out;
}

const ProgramFile& file(const ExportResult& r, const std::string& key) {
  for (const ProgramFile& f : r.files)
    if (f.key == key) return f;
  throw std::runtime_error("no " + key);
}

// Every format of `request`, read back, against T_wobj_tcp = wobj⁻¹ · pose · R_method_tcp.
void check_all_formats(const ExportRequest& request, const Eigen::Matrix3d& R_method_tcp) {
  auto result = export_programs(request);
  ASSERT_TRUE(result) << result.error().pointer << ": " << result.error().message;
  const Eigen::Isometry3d T_wobj_base = request.settings.work_object.frame.to_isometry().inverse();
  auto expect = [&](const geom::Pose& p) {
    const Eigen::Isometry3d T = T_wobj_base * p.to_isometry();
    return Expected{T.translation(), T.linear() * R_method_tcp};
  };
  std::vector<Expected> moved = {expect(request.control_points.front().approach)}, all;
  for (const ControlPoint& c : request.control_points) {
    moved.push_back(expect(c.weld));
    for (const geom::Pose* p : {&c.approach, &c.weld, &c.retreat}) all.push_back(expect(*p));
  }
  moved.push_back(expect(request.control_points.back().retreat));

  const std::string& rapid = file(*result, "rapid").text;
  const auto robtargets = testing::read_rapid_robtargets(rapid);
  expect_same(robtargets, moved, "rapid");
  const auto rapid_moves = testing::read_rapid_moves(rapid);
  ASSERT_EQ(rapid_moves.size(), robtargets.size());
  for (std::size_t i = 0; i < rapid_moves.size(); ++i) EXPECT_EQ(rapid_moves[i], robtargets[i].name);

  const auto e6pos = testing::read_krl_e6pos(file(*result, "krl_dat").text);
  expect_same(e6pos, moved, "krl");
  const auto krl_moves = testing::read_krl_moves(file(*result, "krl_src").text);
  ASSERT_EQ(krl_moves.size(), e6pos.size());
  for (std::size_t i = 0; i < krl_moves.size(); ++i) EXPECT_EQ(krl_moves[i], e6pos[i].name);

  const std::string& ls = file(*result, "ls").text;
  const auto positions = testing::read_ls_positions(ls);
  expect_same(positions, moved, "ls");
  const auto ls_moves = testing::read_ls_moves(ls);
  ASSERT_EQ(ls_moves.size(), positions.size());
  for (std::size_t i = 0; i < ls_moves.size(); ++i) EXPECT_EQ(ls_moves[i], positions[i].name);

  expect_same(testing::read_xml_targets(file(*result, "xml").text), all, "xml");
  expect_same(testing::read_csv_targets(file(*result, "csv").text), all, "csv");
  expect_same(read_json_targets(file(*result, "json").text), all, "json");
}

ExportRequest base_request() {
  ExportRequest r;
  r.settings.tool_axes = {{0, +1}, {2, +1}};  // identity: the programs hold the input rotations
  r.formats = {Format::rapid, Format::krl, Format::ls, Format::xml, Format::json, Format::csv};
  return r;
}

TEST_F(RoundTrip, RandomPosesComeBackFromEveryFormat) {
  for (int trial = 0; trial < 100; ++trial) {
    ExportRequest r = base_request();
    for (int k = 0; k < 4; ++k)
      r.control_points.push_back({random_pose(random_rotation()), random_pose(random_rotation()), random_pose(random_rotation())});
    check_all_formats(r, Eigen::Matrix3d::Identity());
    if (HasFailure()) return;
  }
}

TEST_F(RoundTrip, RotationsAtAndNearBPlusMinus90Degrees) {
  for (double delta : {0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7, 1e-5, -1e-5, 1e-3, -1e-3}) {
    for (int trial = 0; trial < 10; ++trial) {
      ExportRequest r = base_request();
      for (int k = 0; k < 3; ++k)
        r.control_points.push_back({random_pose(near_singular(delta)), random_pose(near_singular(delta)),
                                    random_pose(near_singular(delta))});
      check_all_formats(r, Eigen::Matrix3d::Identity());
      if (HasFailure()) return;
    }
  }
}

TEST_F(RoundTrip, DefaultToolAxesAndAWorkObject) {
  // Default remap: tool x = method y, tool y = method z, tool z = method x (columns of R_method_tcp).
  Eigen::Matrix3d R_method_tcp;
  R_method_tcp << 0, 0, 1,
                  1, 0, 0,
                  0, 1, 0;
  for (int trial = 0; trial < 20; ++trial) {
    ExportRequest r = base_request();
    r.settings.tool_axes = ToolAxes{};
    r.settings.work_object.frame = random_pose(random_rotation());
    for (int k = 0; k < 3; ++k)
      r.control_points.push_back({random_pose(random_rotation()), random_pose(near_singular(0)), random_pose(random_rotation())});
    check_all_formats(r, R_method_tcp);
    if (HasFailure()) return;
  }
}

TEST_F(RoundTrip, SignedRemapFlipsTheAxesAsAsked) {
  // tool x = method -z, tool z = method +y → tool y = z × x = y × (-z) = -x.
  Eigen::Matrix3d R_method_tcp;
  R_method_tcp << 0, -1, 0,
                  0, 0, 1,
                  -1, 0, 0;
  ExportRequest r = base_request();
  r.settings.tool_axes = {{2, -1}, {1, +1}};
  for (int k = 0; k < 3; ++k)
    r.control_points.push_back({random_pose(random_rotation()), random_pose(random_rotation()), random_pose(random_rotation())});
  check_all_formats(r, R_method_tcp);
}

}  // namespace
}  // namespace seampath::programs
