# vilivo_sim_scene: glTF scenes loaded (textures decoded with stb_image, which tinygltf uses too),
# scenes built and generated, semantic classes; the small test scenes.
find_package(TinyGLTF REQUIRED)

add_library(vilivo_sim_scene
  actor_models.cc
  gltf_loader.cc
  scene.cc
  scene_builder.cc
  scene_generator.cc
  semantic_class.cc
  test_scenes.cc
)
target_include_directories(vilivo_sim_scene PUBLIC ${PROJECT_SOURCE_DIR})
# Debian's stb headers (libstb-dev), in the sysroot when cross-compiling.
find_path(VILIVO_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(vilivo_sim_scene PRIVATE ${VILIVO_STB_INCLUDE_DIR})
target_link_libraries(vilivo_sim_scene
  PUBLIC vilivo_core Eigen3::Eigen opencv_core
  PRIVATE TinyGLTF::TinyGLTF stb nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)

vilivo_add_test(vilivo_sim_scene_test
  SOURCES actor_models_test.cc gltf_loader_test.cc scene_builder_test.cc
  LIBS vilivo_sim_scene opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
vilivo_add_fuzzer(gltf_loader_fuzz SOURCES gltf_loader_fuzz.cc LIBS vilivo_sim_scene)
