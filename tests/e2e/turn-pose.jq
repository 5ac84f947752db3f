# A demo cell (seampath-workpiece cell) whose robot pose is turned by $deg degrees about the
# seam: the axis along the nominal part's x (the seam's direction) through the nominal seam's
# middle (rays[1] starts 80 mm out along the corner's bisector from it), so the scanner looks at
# the corner from higher above the flange (+) or lower, more at the web (−), the seam at the same
# depth along its length and the stripes still crossing it at 90°:
#   robot_pose ← Rot(seam, $deg) about that point · robot_pose.
#   jq -c --argjson deg 15 -f turn-pose.jq CELL
# Poses are {position: [x, y, z], quaternion: [w, x, y, z]} (DESIGN.md §2).
def qmul($a; $b):
  [$a[0] * $b[0] - $a[1] * $b[1] - $a[2] * $b[2] - $a[3] * $b[3],
   $a[0] * $b[1] + $a[1] * $b[0] + $a[2] * $b[3] - $a[3] * $b[2],
   $a[0] * $b[2] - $a[1] * $b[3] + $a[2] * $b[0] + $a[3] * $b[1],
   $a[0] * $b[3] + $a[1] * $b[2] - $a[2] * $b[1] + $a[3] * $b[0]];
def rotate($q; $v): qmul(qmul($q; [0] + $v); [$q[0], -$q[1], -$q[2], -$q[3]]) | .[1:];
def plus($a; $b): [range(3) as $i | $a[$i] + $b[$i]];
def times($s; $a): [$a[] * $s];

.rays[1] as $r
| rotate(.nominal_pose.quaternion; [1, 0, 0]) as $seam
| plus($r.origin; times(80; $r.direction)) as $m
| ($deg * 3.141592653589793 / 180) as $t
| ([($t / 2 | cos)] + times(($t / 2 | sin); $seam)) as $q
| .robot_pose = {position: plus(rotate($q; plus(.robot_pose.position; times(-1; $m))); $m),
                 quaternion: qmul($q; .robot_pose.quaternion)}
