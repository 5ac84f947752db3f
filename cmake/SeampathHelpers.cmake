# seampath_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One static library per component; headers under <dir>/include.
function(seampath_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} seampath_warnings)
endfunction()

# seampath_test(<name> LABEL <unit|contract|e2e> SOURCES ... DEPS ...)
function(seampath_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main seampath_warnings)
  target_compile_definitions(${name} PRIVATE
    SEAMPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SEAMPATH_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SEAMPATH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT})
endfunction()

# seampath_embed(<output.cpp> <namespace-function> FILES ...): compiles text files into a lookup
# table so that binaries carry their JSON Schemas and OpenAPI documents (no install paths).
function(seampath_embed output base_dir)
  set(files ${ARGN})
  string(REPLACE ";" "|" file_list "${files}")  # a ';' would split the shell command
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} -DBASE_DIR=${base_dir} -DFILES=${file_list}
            -P ${PROJECT_SOURCE_DIR}/cmake/SeampathEmbed.cmake
    DEPENDS ${files} ${PROJECT_SOURCE_DIR}/cmake/SeampathEmbed.cmake
    COMMENT "Embedding ${base_dir}"
    VERBATIM)
endfunction()
