# vilivo_dataset: the dataset contract of docs/dataset-format.md, read by the odometry and written by
# sim; it belongs to neither and includes only vilivo/core (scripts/check_layers.cmake).
find_package(OpenSSL REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # the fast PNG decoder
add_library(vilivo_dataset
  dataset_files.cc
  dataset_reader.cc
  dataset_verify.cc
  euroc_export.cc
  png_decoder.cc
  png_encoder.cc
  recording_import.cc
  run_deflate.cc
)
vilivo_highway_sources(png_decoder.cc run_deflate.cc)
target_include_directories(vilivo_dataset PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_dataset
  PUBLIC vilivo_core opencv_core
  PRIVATE yaml-cpp opencv_imgcodecs nlohmann_json::nlohmann_json OpenSSL::Crypto PNG::PNG ZLIB::ZLIB PkgConfig::LIBDEFLATE)

vilivo_add_test(vilivo_dataset_test
  SOURCES png_decoder_test.cc png_encoder_test.cc run_deflate_test.cc
  LIBS vilivo_dataset opencv_core opencv_imgcodecs ZLIB::ZLIB)
vilivo_add_fuzzer(png_decoder_fuzz SOURCES png_decoder_fuzz.cc LIBS vilivo_dataset opencv_core opencv_imgcodecs ZLIB::ZLIB)
vilivo_add_fuzzer(manifest_fuzz SOURCES manifest_fuzz.cc LIBS vilivo_dataset nlohmann_json::nlohmann_json)
vilivo_add_fuzzer(recording_can_fuzz SOURCES recording_can_fuzz.cc LIBS vilivo_dataset)
