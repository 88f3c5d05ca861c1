# vilivo_sim_trajectory: scenario files, the exact Ackermann path, the CAN model (written in the
# dataset contract's CSV), and collisions of the path with the scene.
add_library(vilivo_sim_trajectory
  ackermann_path.cc
  actors.cc
  can_model.cc
  collision.cc
  scenario.cc
)
target_include_directories(vilivo_sim_trajectory PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_sim_trajectory
  PUBLIC vilivo_sim_scene vilivo_sim_render vilivo_sim_perturbation vilivo_core vilivo_dataset Eigen3::Eigen
  PRIVATE yaml-cpp)

vilivo_add_test(vilivo_sim_trajectory_test
  SOURCES ackermann_path_test.cc actors_test.cc can_model_test.cc scenario_test.cc
  LIBS vilivo_sim_trajectory)
vilivo_add_fuzzer(scenario_fuzz SOURCES scenario_fuzz.cc LIBS vilivo_sim_trajectory)
