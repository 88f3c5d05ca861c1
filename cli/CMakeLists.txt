add_executable(vilivo_cli
  main.cc
  arguments.cc
  calib_command.cc
  eval_command.cc
  experiment_command.cc
  frontend_command.cc
  run_command.cc
  segmenter_command.cc
  sim_command.cc
)
set_target_properties(vilivo_cli PROPERTIES OUTPUT_NAME vilivo RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(vilivo_cli PRIVATE vilivo_core vilivo_eval vilivo CLI11::CLI11)
# vilivo scene / scenario / sim / export: the simulator and the dataset writer.
target_link_libraries(vilivo_cli PRIVATE vilivo_sim vilivo_dataset)
# vilivo frontend: writes PNGs and JSON.
target_link_libraries(vilivo_cli PRIVATE vilivo_frontend vilivo_dataset opencv_imgcodecs nlohmann_json::nlohmann_json)
# vilivo experiment: odometry modes over a rendered scenario or a dataset, evaluated.
find_package(TBB REQUIRED)
target_link_libraries(vilivo_cli PRIVATE vilivo_experiment TBB::tbb)
