# The sample T-joint job request from a demo cell: the nominal CAD ($cad, placed at the cell's
# nominal pose; left out when $mode is "online"), the cell's seam picks, one stripe scan ($image)
# and 0.3 mm thresholds.  jq -c --arg cad ID --arg image ID --arg mode cad|online -f tjoint-job.jq CELL
{path: {rays: .rays}, scans: [{image: $image, calibration, robot_pose, hand_eye}],
 thresholds: {global_rmse_mm: 0.3, local_rmse_mm: 0.3}, export: {formats: ["rapid", "krl", "xml", "json"]}}
+ (if $mode == "online" then {} else {cad: {artifact: $cad, units: "mm", pose: .nominal_pose}} end)
