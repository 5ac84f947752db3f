# The scan service's simulate request for the sample T-joint where it really lies, from a demo
# cell (seampath-workpiece cell): jq -c --arg mesh ID --argjson seed N -f tjoint-simulate.jq CELL
{mesh: $mesh, units: "mm", mesh_pose: .true_pose, calibration, robot_pose, hand_eye,
 options: {noise_sigma: 2, seed: $seed}}
