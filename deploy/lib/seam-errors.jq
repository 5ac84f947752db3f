# Distance (mm) of each translated control point of a finished job from the true seam point:
# jq --argjson truth '[[x,y,z], …]' -f seam-errors.jq JOB
[.result.control_points | to_entries[] | .key as $k | .value.translated as $t |
 ([range(3) | ($t[.] - $truth[$k][.]) | . * .] | add | sqrt)]
