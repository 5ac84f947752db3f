#pragma once
// seampath_export_core: step 6 of the method (paper §6, the hand-over to the robot). A verified
// path (per control point approach, weld and retreat poses in the base frame, the method's frame
// of DESIGN.md §3 with x along u) plus program settings in; the text of each robot program file
// out. Pure: no HTTP, no JSON transport, no artifacts.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "seampath/geometry/types.hpp"

namespace seampath::programs {

struct ControlPoint {
  geom::Pose approach, weld, retreat;  // base frame, method frame (x along u)
};

// A signed axis of the method's frame, e.g. "+y" or "-x".
struct SignedAxis {
  int axis = 0;   // 0 = x, 1 = y, 2 = z
  int sign = +1;  // +1 or -1
};

// Which method axis each TCP axis is; tool y = tool z × tool x. Default: ABB/KUKA/FANUC torches
// approach along their z, so tool z = method x (along u) and tool x = method y (along the seam).
struct ToolAxes {
  SignedAxis x{1, +1};
  SignedAxis z{0, +1};
};

struct ToolData {
  std::string name = "tSeampath";
  geom::Pose tcp;  // flange ← TCP
  double mass_kg = 1.0;
  geom::Vec3 cog_mm = geom::Vec3::Zero();  // centre of gravity in the flange frame
};

struct WorkObject {
  std::string name = "wobjSeampath";
  geom::Pose frame;  // base ← work object; identity = targets in the base frame
};

struct Speeds {
  double approach = 100, weld = 10, retreat = 100;  // mm/s
};

// Blending at points that need no exact stop. The first and last weld points and the retreat
// always stop exactly (arc start, arc end, end of program).
struct Blending {
  double weld_mm = 1;      // RAPID zone radius, KRL $APO.CDIS along the weld; 0 = exact stop
  double transit_mm = 10;  // the same at the approach point
  int weld_cnt = 50;       // FANUC CNT along the weld (0 = FINE)
  int transit_cnt = 100;   // FANUC CNT at the approach point
};

struct Process {
  std::string seam_data = "seam1";  // RAPID seamdata on the controller
  std::string weld_data = "weld1";  // RAPID welddata on the controller
  int arc_schedule = 1;             // FANUC Arc Start[n] / Arc End[n]
};

struct FanucFrames {
  int user_frame = 0;  // UF: must hold the work object on the controller (0 = world)
  int user_tool = 1;   // UT: must hold the tool's TCP on the controller
};

struct Settings {
  std::string program = "SeampathWeld";   // RAPID PROC, KRL DEF, FANUC /PROG (upper case)
  std::string module = "SeampathModule";  // RAPID MODULE
  ToolData tool;
  WorkObject work_object;
  Speeds speeds;
  int joint_speed_percent = 100;  // KRL BAS(#VEL_PTP), FANUC J …%
  Blending blending;
  std::optional<Process> process;  // set = arc welding (ArcLStart/ArcL/ArcLEnd, Arc Start/End)
  ToolAxes tool_axes;
  FanucFrames fanuc;
};

enum class Format { rapid, krl, ls, xml, json, csv };

struct ExportRequest {
  std::vector<ControlPoint> control_points;
  Settings settings;
  std::vector<Format> formats;
};

// One file written; `key` is the job's `programs` key (DESIGN.md §5).
struct ProgramFile {
  std::string key;  // rapid, krl_src, krl_dat, ls, xml, json, csv
  std::string file_name;
  std::string media_type;
  std::string text;
};

struct ExportSummary {
  std::size_t control_points = 0;
  std::size_t moves = 0;  // motion instructions of the robot programs
  double weld_length_mm = 0;
  double path_length_mm = 0;  // approach → welds → retreat
  double weld_time_s = 0;     // weld length / weld speed
};

struct ExportResult {
  std::vector<ProgramFile> files;  // in the order of the formats asked
  ExportSummary summary;
  std::vector<std::string> warnings;
};

// An invalid input: `pointer` names the field in the request layout of POST /v1/programs
// (e.g. "/path/1/weld/quaternion", "/settings/tool/name").
struct ExportError {
  std::string pointer;
  std::string message;
};

// Tolerance of the unit-quaternion check: | |q| - 1 | ≤ 1e-6, as the geometry codec.
inline constexpr double kUnitQuaternionTolerance = 1e-6;
// Two consecutive targets closer than this in position and orientation are the same target.
inline constexpr double kSameTargetMm = 1e-3;
inline constexpr double kSameTargetRad = 1e-6;

[[nodiscard]] tl::expected<ExportResult, ExportError> export_programs(const ExportRequest& request);

// Parsing helpers shared by the HTTP shell and the tests.
[[nodiscard]] std::optional<Format> parse_format(const std::string& name);
[[nodiscard]] std::optional<SignedAxis> parse_axis(const std::string& name);  // "+x", "-y", …
[[nodiscard]] std::string axis_name(SignedAxis a);

}  // namespace seampath::programs
