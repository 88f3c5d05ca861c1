cmake_minimum_required(VERSION 3.22)
project(vilivo VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VILIVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VILIVO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VILIVO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer targets (clang only; scripts/fuzz.sh): everything is compiled for fuzzing with ASan and
# UBSan, and the fuzz programs link libFuzzer. Build only the fuzz targets in such a tree.
option(VILIVO_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
# Unity builds: each target's sources compiled a few at a time in one translation unit, which
# spares re-parsing Eigen, Ceres and OpenCV (on 2 cores the sanitizer tree builds in 7.5 min
# instead of 9.8). Names in anonymous namespaces must then differ between files of one target.
option(VILIVO_UNITY_BUILD "Compile targets as unity translation units" ON)
set(CMAKE_UNITY_BUILD ${VILIVO_UNITY_BUILD})

add_compile_options(-Wall -Wextra)
# The same bytes on every machine (docs/renderer.md, "Determinism"): no product and sum fused into
# one rounding anywhere. GCC contracts by default in GNU mode and on every target with FMA (AVX2,
# AVX-512, all of aarch64), in plain code and in vector code alike.
add_compile_options(-ffp-contract=off)
# The SIMD targets each Highway kernel is compiled for (vilivo/core/simd.h, docs/simd.md): on x86
# SSE4, AVX2, AVX-512 and the scalar fallback; on Arm NEON and scalar. Left out: SSSE3 (between
# SSE4 and scalar, no CPU of interest lacks SSE4) and AVX3_DL, to keep compile time; SVE in all its
# forms, whose vectors are sizeless types that C++ cannot keep in arrays, as most kernels here do.
# Scalar too where the baseline is better (NEON on aarch64): the tests compare every target with it.
add_compile_definitions("HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL|HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)"
                        HWY_COMPILE_ALL_ATTAINABLE)
if(VILIVO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VILIVO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VILIVO_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
find_package(hwy 1.0 REQUIRED)  # Google Highway: every SIMD kernel, one source for all targets

if(VILIVO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(VILIVO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# vilivo_highway_sources(src...): the Highway kernel files of a target (vilivo/core/simd.h).
# foreach_target includes such a file again once per SIMD target, which a unity translation unit
# would repeat for the other files in it: each is compiled on its own.
function(vilivo_highway_sources)
  set_source_files_properties(${ARGN} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()

# vilivo_add_test(NAME SOURCES src.cc... LIBS lib... [LABEL label]): one GoogleTest binary whose
# tests carry one ctest label: "unit" unless LABEL says otherwise ("cli", "e2e", "browser").
# The sanitizer run (scripts/test-sanitizers.sh) leaves out "e2e" and "browser".
function(vilivo_add_test name)
  if(NOT VILIVO_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS ${ARG_LABEL}
    DISCOVERY_TIMEOUT 60)
endfunction()

# A libFuzzer target (scripts/fuzz.sh): vilivo_add_fuzzer(name SOURCES ... LIBS ...), built only in
# a VILIVO_BUILD_FUZZERS tree.
function(vilivo_add_fuzzer name)
  if(NOT VILIVO_BUILD_FUZZERS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

# The layers (scripts/check_layers.cmake): checked on every build, and as a test with a fixture tree
# that breaks them.
add_custom_target(vilivo_layer_check ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/scripts/check_layers.cmake
  COMMENT "Checking the include layers"
  VERBATIM)
if(VILIVO_BUILD_TESTS)
  add_test(NAME Layers.TheSourceTreeKeepsItsLayers
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/scripts/check_layers.cmake)
  add_test(NAME Layers.AForbiddenIncludeFails
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/tests/data/layers -P ${PROJECT_SOURCE_DIR}/scripts/check_layers.cmake)
  set_tests_properties(Layers.TheSourceTreeKeepsItsLayers Layers.AForbiddenIncludeFails PROPERTIES LABELS unit)
  set_tests_properties(Layers.AForbiddenIncludeFails PROPERTIES
    PASS_REGULAR_EXPRESSION "check_layers: 7 include\\(s\\) across a forbidden edge")
endif()

add_subdirectory(vilivo)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(cli)
if(VILIVO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
