# Benchmarks print figures; they are never timed tests.
#   cmake --build build --target bench_http      (wrk against the HTTP layer)
#   cmake --build build --target bench_jobs      (the sample welding job end to end)
#   build/tests/bench/cad_pick/bench_cad_pick    (picking vs raw Embree vs Open3D)
#   build/tests/bench/cad_visible/bench_cad_visible
#   build/tests/bench/view_sweep/bench_view_sweep  (issue 15's view sweep: docs/view-sweep.md)
add_custom_target(bench_http
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/http_wrk.sh ${PROJECT_BINARY_DIR}
  DEPENDS seampath-orchestrator
  USES_TERMINAL)
# The sample welding job on the five services: submission → verdict and jobs per minute.
add_custom_target(bench_jobs
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/jobs_wall.sh ${PROJECT_BINARY_DIR}
  DEPENDS seampath-orchestrator seampath-cad seampath-scan seampath-registration seampath-export seampath-workpiece
  USES_TERMINAL)
# Open3D is only a peer to compare against; without it the comparison column is left out.
find_package(Open3D QUIET)
foreach(dir cad_pick cad_visible cad_http scan_decode registration_icp registration_rmse registration_verify view_sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
