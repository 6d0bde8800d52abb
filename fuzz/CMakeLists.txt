# libFuzzer targets of acslam's input parsers (see fuzz_targets.h). A standalone project, built
# by `scripts/acslam fuzz` in .build-fuzz/ with clang: only the sources the parsers need are
# compiled, instrumented for coverage and with AddressSanitizer + UndefinedBehaviorSanitizer.
cmake_minimum_required(VERSION 3.16)
project(acslam_fuzz CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(ACSLAM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. REALPATH)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED tinyxml2)

set(SANITIZERS address,undefined)
add_compile_options(-fno-omit-frame-pointer -fno-sanitize-recover=all -Wall -Wextra)

include_directories(${ACSLAM_ROOT}/core/include ${ACSLAM_ROOT}/sim_ode/include ${ACSLAM_ROOT}/experiment/include)
include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${YAML_CPP_INCLUDE_DIR}
                    ${TINYXML2_INCLUDE_DIRS})

# The code under test: world files (and their rasterisation), maps, plugin configurations,
# the method presets' executor/experiment sections.
# (the list is shared with the main build's link check: fuzz/sources.cmake)
include(${ACSLAM_ROOT}/fuzz/sources.cmake)
list(TRANSFORM ACSLAM_FUZZ_SOURCES PREPEND ${ACSLAM_ROOT}/)
add_library(acslam_fuzz_code STATIC ${ACSLAM_FUZZ_SOURCES})
target_compile_options(acslam_fuzz_code PRIVATE -fsanitize=fuzzer-no-link,${SANITIZERS})
target_link_libraries(acslam_fuzz_code PUBLIC opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp
                      ${TINYXML2_LIBRARIES})

# fuzz_<target>: one per function of fuzz_targets.h.
foreach(pair world:fuzzWorld map:fuzzMap config:fuzzConfig settings:fuzzSettings)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 function)
  add_executable(fuzz_${name} fuzz_entry.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE ACSLAM_FUZZ_FUNCTION=acslam_fuzz::${function}
                             ACSLAM_SOURCE_DIR="${ACSLAM_ROOT}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SANITIZERS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${SANITIZERS})
  target_link_libraries(fuzz_${name} acslam_fuzz_code)
endforeach()
