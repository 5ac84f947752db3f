// Golden files (tests/golden/export/): the three-point seam in every format, byte for byte.
// They were read by hand once (README "Robot programs"); SEAMPATH_UPDATE_GOLDEN=1 rewrites them
// after an intended change, and the diff is then reviewed like code.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "export_fixture.hpp"

namespace seampath::programs {
namespace {

const std::filesystem::path kGoldenDir = std::filesystem::path(SEAMPATH_SOURCE_DIR) / "tests/golden/export";

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ExportGolden, ThreePointSeamInEveryFormat) {
  auto result = export_programs(testing::three_point_request());
  ASSERT_TRUE(result) << result.error().pointer << ": " << result.error().message;
  ASSERT_EQ(result->files.size(), 7u);  // krl is two files
  const bool update = std::getenv("SEAMPATH_UPDATE_GOLDEN") != nullptr;
  for (const ProgramFile& f : result->files) {
    const auto path = kGoldenDir / f.file_name;
    if (update) std::ofstream(path, std::ios::binary) << f.text;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_EQ(f.text, read_file(path)) << f.key << " differs from " << path;
  }
}

TEST(ExportGolden, FileNamesAndMediaTypes) {
  auto result = export_programs(testing::three_point_request());
  ASSERT_TRUE(result);
  const std::vector<std::array<std::string, 3>> expected = {
      {"rapid", "TeeFilletModule.mod", "text/x-rapid"}, {"krl_src", "TeeFillet.src", "text/x-krl"},
      {"krl_dat", "TeeFillet.dat", "text/x-krl"},      {"ls", "TEEFILLET.LS", "text/x-fanuc-ls"},
      {"xml", "TeeFillet.xml", "application/xml"},     {"json", "TeeFillet.json", "application/json"},
      {"csv", "TeeFillet.csv", "text/csv"}};
  ASSERT_EQ(result->files.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(result->files[i].key, expected[i][0]);
    EXPECT_EQ(result->files[i].file_name, expected[i][1]);
    EXPECT_EQ(result->files[i].media_type, expected[i][2]);
  }
  // Summary: welds 100 → 150 → 200 mm; path adds 50 mm in and 50 mm out.
  EXPECT_EQ(result->summary.control_points, 3u);
  EXPECT_EQ(result->summary.moves, 5u);
  EXPECT_NEAR(result->summary.weld_length_mm, 100.0, 1e-9);
  EXPECT_NEAR(result->summary.path_length_mm, 200.0, 1e-9);
  EXPECT_NEAR(result->summary.weld_time_s, 12.5, 1e-9);
}

}  // namespace
}  // namespace seampath::programs
