# The evaluator: Relative Error and ATE on TUM trajectories, the regression check and the accuracy
# dashboard (issue 7). Depends on vilivo_core's geometry and TUM I/O only, never on sim/ or the
# odometry, so it scores any estimator's trajectory.
add_library(vilivo_eval
  alignment.cc
  association.cc
  ate.cc
  dashboard.cc
  evaluation.cc
  metrics_json.cc
  regression.cc
  relative_error.cc
  statistics.cc
)
target_include_directories(vilivo_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_eval PUBLIC vilivo_core Eigen3::Eigen nlohmann_json::nlohmann_json)
# The plotting script the dashboard runs (with Debian's /usr/bin/python3 and matplotlib).
target_compile_definitions(vilivo_eval PRIVATE
  VILIVO_EVAL_PLOTS_PY="${CMAKE_CURRENT_SOURCE_DIR}/plots.py")

vilivo_add_test(vilivo_eval_test
  SOURCES
    alignment_test.cc
    association_test.cc
    dashboard_test.cc
    evaluation_test.cc
    metrics_json_test.cc
    regression_test.cc
    relative_error_test.cc
    statistics_test.cc
  LIBS vilivo_eval)

# The programs: `vilivo eval` / `vilivo dashboard` exit codes and files, and the dashboard in
# headless Chromium (skips when chromium is not installed).
vilivo_add_test(vilivo_eval_cli_test SOURCES eval_cli_test.cc LIBS vilivo_eval LABEL cli)
if(TARGET vilivo_eval_cli_test)
  target_compile_definitions(vilivo_eval_cli_test PRIVATE
    VILIVO_CLI="$<TARGET_FILE:vilivo_cli>"
    VILIVO_EVAL_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(vilivo_eval_cli_test vilivo_cli)
endif()

# The experiment layer (vilivo_experiment), the one place that joins sim, the odometry and eval.
add_subdirectory(experiment)
