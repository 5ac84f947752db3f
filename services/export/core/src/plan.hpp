#pragma once
// What every writer prints: the targets in the robot's terms (TCP convention, work-object frame)
// and the motion sequence over them. Built once, after validation.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "seampath/export/program.hpp"

namespace seampath::programs {

enum class Role { approach, weld, retreat };

struct Target {
  Role role = Role::weld;
  std::size_t control_point = 0;   // 0-based
  geom::Vec3 position_mm;          // work-object frame
  Eigen::Quaterniond rotation;     // work object ← TCP, w ≥ 0
  std::string label() const;       // "approach1", "weld2", … (1-based)
};

enum class SpeedKind { approach, weld, retreat };
enum class ZoneKind { fine, transit, weld };
enum class ArcEvent { none, start, on, end };

struct Move {
  std::size_t target = 0;  // index into Plan::targets
  bool joint = false;      // joint move (MoveJ, PTP, J) or linear (MoveL, LIN, L)
  SpeedKind speed = SpeedKind::approach;
  ZoneKind zone = ZoneKind::fine;
  ArcEvent arc = ArcEvent::none;
};

struct Plan {
  std::vector<Target> targets;  // every pose: approach, weld, retreat of point 1, then point 2, …
  std::vector<Move> moves;      // approach 1 (joint), welds 1..N, retreat N
  std::vector<std::size_t> moved_targets() const;  // targets the moves visit, in order
};

// The method frame's rotation turned into the TCP's (columns: tool x, y, z in method axes).
[[nodiscard]] Eigen::Matrix3d tool_axes_matrix(const ToolAxes& axes);

// Precondition: validate() accepted the request.
[[nodiscard]] Plan build_plan(const ExportRequest& request);

// The first invalid field, if any (DESIGN.md §2 and issue 6 point 4).
[[nodiscard]] std::optional<ExportError> validate(const ExportRequest& request);

}  // namespace seampath::programs
