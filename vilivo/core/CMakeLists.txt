add_library(vilivo_core
  camera_factory.cc
  camera_model.cc
  double_sphere.cc
  file_io.cc
  kannala_brandt.cc
  path_policy.cc
  pinhole.cc
  progress.cc
  radial_poly.cc
  rig.cc
  rig_check.cc
  rig_import.cc
  simd.cc
  tum.cc
  warnings.cc
  yaml_document.cc
)
target_include_directories(vilivo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_core
  PUBLIC Eigen3::Eigen hwy::hwy
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

# The main() of the benchmark programs (a SIMD target from VILIVO_SIMD_TARGET, named in the report).
if(VILIVO_BUILD_BENCHMARKS)
  add_library(vilivo_bench_main STATIC bench_main.cc)
  target_link_libraries(vilivo_bench_main PUBLIC vilivo_core benchmark::benchmark)
endif()

vilivo_add_test(vilivo_core_test
  SOURCES camera_model_test.cc counter_rng_test.cc file_io_test.cc path_policy_test.cc rig_test.cc simd_test.cc yaml_document_test.cc se2_test.cc tum_test.cc
  LIBS vilivo_core opencv_core opencv_calib3d)
vilivo_add_fuzzer(text_inputs_fuzz SOURCES text_inputs_fuzz.cc LIBS vilivo_core)
