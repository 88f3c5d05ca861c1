# vilivo_frontend: surround view, free-space segmentation stage, virtual LiDAR, ground features.
# It takes images, calibration and odometry as from a real car: no dependency on sim/.
add_library(vilivo_frontend
  banded_distance.cc
  body_mask.cc
  exact_grey.cc
  exact_resize.cc
  free_space_segmenter.cc
  ground_features.cc
  ground_homography.cc
  inspection.cc
  masked_orb.cc
  laser_scan.cc
  noisy_segmenter.cc
  onnx_segmenter.cc
  opencv_fisheye_import.cc
  run_components.cc
  segmenters.cc
  surround_view.cc
  surround_view_check.cc
  surround_view_walk.cc
  virtual_lidar.cc
)
target_include_directories(vilivo_frontend PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_frontend
  PUBLIC vilivo_core Eigen3::Eigen opencv_core opencv_features2d
  PRIVATE opencv_imgproc opencv_calib3d opencv_dnn nlohmann_json::nlohmann_json yaml-cpp)
vilivo_highway_sources(banded_distance.cc exact_grey.cc exact_resize.cc masked_orb.cc noisy_segmenter.cc run_components.cc
                       surround_view_walk.cc)
# The shipped model's location (defaultOnnxModel()).
set_source_files_properties(onnx_segmenter.cc PROPERTIES COMPILE_DEFINITIONS VILIVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

vilivo_add_test(vilivo_frontend_test
  SOURCES banded_distance_test.cc exact_grey_test.cc exact_resize_test.cc ground_features_test.cc ground_homography_test.cc laser_scan_test.cc masked_orb_test.cc noisy_segmenter_test.cc run_components_test.cc surround_view_test.cc
          virtual_lidar_test.cc
  LIBS vilivo_frontend opencv_imgproc opencv_calib3d opencv_features2d nlohmann_json::nlohmann_json)

# The ONNX segmenter: bad models, the shipped model's conventions (IoU on rendered frames: tests/).
vilivo_add_test(vilivo_frontend_onnx_test
  SOURCES onnx_segmenter_test.cc
  LIBS vilivo_frontend opencv_core)

if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_frontend_bench surround_view_bench.cc)
  target_link_libraries(vilivo_frontend_bench PRIVATE vilivo_frontend opencv_imgproc vilivo_bench_main)
endif()
vilivo_add_fuzzer(laser_scan_fuzz SOURCES laser_scan_fuzz.cc LIBS vilivo_frontend)
vilivo_add_fuzzer(calibration_fuzz SOURCES calibration_fuzz.cc LIBS vilivo_frontend)
