# vilivo_sim_perturbation: what goes wrong with a car's sensors (a scenario's perturbations): the
# cameras' mount errors, dropouts and exposure steps the renderer applies, the CAN timing and
# wheel slip the CAN model applies. Pure functions of the block and its seed.
add_library(vilivo_sim_perturbation
  perturbations.cc
)
target_include_directories(vilivo_sim_perturbation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_sim_perturbation
  PUBLIC vilivo_sim_render vilivo_core Eigen3::Eigen nlohmann_json::nlohmann_json)

vilivo_add_test(vilivo_sim_perturbation_test
  SOURCES perturbations_test.cc
  LIBS vilivo_sim_perturbation)
