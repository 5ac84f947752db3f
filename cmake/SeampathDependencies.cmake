# Every third-party dependency, found the way its Debian bookworm package allows (DESIGN.md §7).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS system program_options)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(assimp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
# Debian's VTK 9.1 (pulled in by PCL) names MPI::MPI_C in its link interface.
find_package(MPI COMPONENTS C)
find_package(PCL REQUIRED COMPONENTS common io kdtree search features registration)
find_package(embree 3 REQUIRED)
find_package(tl-expected REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# nanoflann and valijson ship headers only; Debian installs no usable CMake config for both.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
add_library(seampath_nanoflann INTERFACE)
target_include_directories(seampath_nanoflann SYSTEM INTERFACE ${NANOFLANN_INCLUDE_DIR})

# liblzf (Marc Lehmann's LZF, the format of PCD's binary_compressed): Debian ships no CMake config.
find_path(LZF_INCLUDE_DIR lzf.h PATH_SUFFIXES liblzf REQUIRED)
find_library(LZF_LIBRARY lzf REQUIRED)
add_library(seampath_lzf INTERFACE)
target_include_directories(seampath_lzf SYSTEM INTERFACE ${LZF_INCLUDE_DIR})
target_link_libraries(seampath_lzf INTERFACE ${LZF_LIBRARY})

find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
add_library(seampath_valijson INTERFACE)
target_include_directories(seampath_valijson SYSTEM INTERFACE ${VALIJSON_INCLUDE_DIR})
