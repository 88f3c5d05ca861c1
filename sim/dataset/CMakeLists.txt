# vilivo_sim_dataset: a scenario rendered into a dataset (docs/dataset-format.md, the contract in
# vilivo/dataset/), resumable, and the same frames streamed as a FrameSource.
find_package(TBB REQUIRED)

add_library(vilivo_sim_dataset
  dataset_writer.cc
  rendered_sequence.cc
)
target_include_directories(vilivo_sim_dataset PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_sim_dataset
  PUBLIC vilivo_sim_trajectory vilivo_sim_render vilivo_sim_scene vilivo_dataset vilivo_core opencv_core
  PRIVATE TBB::tbb nlohmann_json::nlohmann_json opencv_imgcodecs)

if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_writer_bench dataset_writer_bench.cc)
  target_link_libraries(vilivo_writer_bench PRIVATE vilivo_sim_dataset TBB::tbb opencv_imgcodecs vilivo_bench_main)
endif()

vilivo_add_test(vilivo_sim_dataset_test
  SOURCES dataset_writer_test.cc
  LIBS vilivo_sim_dataset vilivo_dataset nlohmann_json::nlohmann_json opencv_imgcodecs)
# Kills a real `vilivo sim` run and resumes it (the CLI target is defined in cli/).
vilivo_add_test(vilivo_sim_resume_test SOURCES dataset_resume_test.cc LIBS vilivo_core)
if(TARGET vilivo_sim_resume_test)
  target_compile_definitions(vilivo_sim_resume_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  add_dependencies(vilivo_sim_resume_test vilivo_cli)
endif()
