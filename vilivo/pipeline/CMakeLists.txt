# vilivo: the odometry as a whole (front end + tracker over a dataset). No dependency on sim/.
add_library(vilivo
  odometry_pipeline.cc
)
target_include_directories(vilivo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo
  PUBLIC vilivo_backend vilivo_frontend vilivo_dataset vilivo_core
  PRIVATE opencv_core)
