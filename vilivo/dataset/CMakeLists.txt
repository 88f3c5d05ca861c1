# vilivo_dataset: the dataset layout of docs/dataset-format.md, read by the odometry and written by
# sim. It knows nothing of sim/.
find_package(OpenSSL REQUIRED)
add_library(vilivo_dataset
  dataset_files.cc
  dataset_reader.cc
  euroc_export.cc
)
target_include_directories(vilivo_dataset PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_dataset
  PUBLIC vilivo_core opencv_core
  PRIVATE yaml-cpp opencv_imgcodecs nlohmann_json::nlohmann_json OpenSSL::Crypto)
