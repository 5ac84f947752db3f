# The web HMI bundle (issue 8): `npm ci` into the build tree, then esbuild bundles services/hmi/src
# (three.js included) into ${SEAMPATH_HMI_DIST}: index.html and assets/. Only when Node.js and npm
# are found; the C++ build never needs them (the orchestrator then serves no HMI). Everything is
# written under the build tree, so several build dirs of one checkout never race on node_modules.
# Included from services/orchestrator/api/CMakeLists.txt, which bakes SEAMPATH_HMI_DIST into the
# orchestrator as the default --hmi-dir.
find_program(SEAMPATH_NODE node)
find_program(SEAMPATH_NPM npm)
set(_hmi_default OFF)
if(SEAMPATH_NODE AND SEAMPATH_NPM)
  set(_hmi_default ON)
endif()
option(SEAMPATH_BUILD_HMI "Bundle the web HMI with npm (needs node and npm)" ${_hmi_default})

set(SEAMPATH_HMI_SOURCE_DIR ${PROJECT_SOURCE_DIR}/services/hmi)
set(SEAMPATH_HMI_WORK_DIR ${PROJECT_BINARY_DIR}/services/hmi)
set(SEAMPATH_HMI_DIST "")
if(SEAMPATH_BUILD_HMI)
  if(NOT SEAMPATH_NODE OR NOT SEAMPATH_NPM)
    message(FATAL_ERROR "SEAMPATH_BUILD_HMI needs node and npm (deploy/install-deps.sh installs them)")
  endif()
  set(SEAMPATH_HMI_DIST ${SEAMPATH_HMI_WORK_DIR}/dist)
  set(_hmi_stamp ${SEAMPATH_HMI_WORK_DIR}/npm-ci.stamp)
  # npm ci only when the lock file changes (it deletes node_modules first).
  add_custom_command(
    OUTPUT ${_hmi_stamp}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SEAMPATH_HMI_WORK_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SEAMPATH_HMI_SOURCE_DIR}/package.json
            ${SEAMPATH_HMI_SOURCE_DIR}/package-lock.json ${SEAMPATH_HMI_WORK_DIR}
    COMMAND ${SEAMPATH_NPM} ci --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${_hmi_stamp}
    WORKING_DIRECTORY ${SEAMPATH_HMI_WORK_DIR}
    DEPENDS ${SEAMPATH_HMI_SOURCE_DIR}/package.json ${SEAMPATH_HMI_SOURCE_DIR}/package-lock.json
    COMMENT "HMI: npm ci (three, esbuild, playwright-core)"
    VERBATIM)
  file(GLOB _hmi_sources CONFIGURE_DEPENDS ${SEAMPATH_HMI_SOURCE_DIR}/src/*)
  add_custom_command(
    OUTPUT ${SEAMPATH_HMI_DIST}/index.html ${SEAMPATH_HMI_DIST}/assets/app.js
    COMMAND ${SEAMPATH_NODE} ${SEAMPATH_HMI_SOURCE_DIR}/build.mjs --outdir ${SEAMPATH_HMI_DIST}
            --node-modules ${SEAMPATH_HMI_WORK_DIR}/node_modules
    DEPENDS ${_hmi_stamp} ${_hmi_sources} ${SEAMPATH_HMI_SOURCE_DIR}/build.mjs
    COMMENT "HMI: esbuild bundle into ${SEAMPATH_HMI_DIST}"
    VERBATIM)
  add_custom_target(seampath-hmi ALL DEPENDS ${SEAMPATH_HMI_DIST}/index.html ${SEAMPATH_HMI_DIST}/assets/app.js)
endif()
