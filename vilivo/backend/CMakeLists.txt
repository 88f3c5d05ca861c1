# vilivo_backend: motion prediction, matchers, RANSAC, the Ceres pose solve and local BA, the
# keyframe rule and the tracker. Like the front end, no dependency on sim/.
find_package(Ceres REQUIRED)

add_library(vilivo_backend
  block_estimate.cc
  direct_matcher.cc
  local_bundle_adjustment.cc
  motion_prediction.cc
  odometry_check.cc
  pose_solver.cc
  pose_tracker.cc
  ransac.cc
  scan_matcher.cc
)
target_include_directories(vilivo_backend PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_backend
  PUBLIC vilivo_core vilivo_frontend Eigen3::Eigen
  PRIVATE Ceres::ceres)

vilivo_add_test(vilivo_backend_test
  SOURCES backend_solvers_test.cc block_estimate_test.cc motion_prediction_test.cc pose_tracker_test.cc ransac_test.cc
          scan_matcher_test.cc
  LIBS vilivo_backend)

if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_backend_bench scan_matcher_bench.cc)
  target_link_libraries(vilivo_backend_bench PRIVATE vilivo_backend vilivo_bench_main)
endif()
