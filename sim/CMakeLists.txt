# vilivo_sim: glTF scenes, the Embree fisheye renderer, trajectories and sensors.
find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED)

add_library(vilivo_sim
  scene.cc
  semantic_class.cc
)
target_include_directories(vilivo_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_sim
  PUBLIC vilivo_core Eigen3::Eigen opencv_core
  PRIVATE embree TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
target_include_directories(vilivo_sim PRIVATE /usr/include/stb)
