# End-to-end tests (label e2e): shell scripts that drive the deployment artefacts.

# Static checks of deploy/docker-compose.yml and docker/Dockerfile; exit 77 (skipped) when
# docker-compose is not installed.
add_test(NAME compose_config
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/e2e/compose_config_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(compose_config PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 60)

# deploy/launch.sh on ephemeral ports: the five services start, answer /healthz, share
# artifacts through the orchestrator and stop gracefully. Uses the service binaries of this
# build tree (built by the default `all` target).
add_test(NAME launcher_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launcher_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(launcher_e2e PROPERTIES LABELS e2e TIMEOUT 120)

# The web HMI in headless Chromium (issue 8).
add_subdirectory(hmi)

# The README's main command on this build's binaries (issue 7): the T-joint job proceeds with every
# control point within 0.3 mm of the true seam and RAPID weld targets equal to them; the deformed
# part is flagged and exports nothing.
add_test(NAME sample_job_e2e
         COMMAND ${PROJECT_SOURCE_DIR}/deploy/run-sample-job.sh --base-port 0 --build-dir ${PROJECT_BINARY_DIR} --no-build)
set_tests_properties(sample_job_e2e PROPERTIES LABELS e2e TIMEOUT 300
                     ENVIRONMENT "SEAMPATH_SAMPLE_OUT=${PROJECT_BINARY_DIR}/sample-job-output")

# The orchestrator's welding jobs on the five real services (deploy/launch.sh --auth): the
# T-joint job and its RAPID program, the skewed part flagged, online mode, a registration and
# an orchestrator crash mid-job, 50 jobs at once, an interrupted upload. Needs the service
# binaries and tools/workpiece of this build tree (the default `all` target).
add_test(NAME jobs_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/jobs_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(jobs_e2e PROPERTIES LABELS e2e TIMEOUT 600)

# What the view sweep (tests/sweep) does in the core, through the job API on the five real
# services: an online job on the sample cell's stripe image picks on the scan's points (p2 within
# 0.2 mm of the true seam), and a job with a second scan from a turned pose sees the CAD from both
# scanners and is as accurate as the one-scan job (within 0.05 mm). Needs the service binaries
# and tools/workpiece of this build tree.
add_test(NAME job_views_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/job_views_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(job_views_e2e PROPERTIES LABELS e2e TIMEOUT 120)
