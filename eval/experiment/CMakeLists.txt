# vilivo_experiment: the odometry modes over a rendered scenario or a dataset, evaluated into a
# results tree; the scenario's noise for the front end; segmentation data and scores; the odometry
# benchmark. The one place that joins sim, the odometry and eval: the rest of eval/ knows only
# vilivo/core (scripts/check_layers.cmake).
add_library(vilivo_experiment experiment.cc scenario_noise.cc segmentation_data.cc segmentation_errors.cc
  segmentation_noise_fit.cc)
target_include_directories(vilivo_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_experiment
  PUBLIC vilivo_eval vilivo vilivo_sim
  PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs)

# The odometry per frame on one core, on a sequence rendered once into memory (issue 6).
if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_odometry_bench odometry_bench.cc)
  target_link_libraries(vilivo_odometry_bench PRIVATE vilivo_experiment vilivo_bench_main opencv_core)
endif()

# The segmenter's error statistics and the noise model's fit to them.
vilivo_add_test(vilivo_experiment_test
  SOURCES segmentation_errors_test.cc segmentation_noise_fit_test.cc
  LIBS vilivo_experiment opencv_imgproc)
