# vilivo_sim: glTF scenes, the Embree fisheye renderer (and its OSMesa cross-check), trajectories
# and sensors.
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(TinyGLTF REQUIRED)
find_package(TBB REQUIRED)

add_library(vilivo_sim
  ackermann_path.cc
  can_model.cc
  collision.cc
  dataset_writer.cc
  embree_scene.cc
  fisheye_rays.cc
  frame_renderer.cc
  gltf_loader.cc
  osmesa_renderer.cc
  render_comparison.cc
  rendered_sequence.cc
  renderer.cc
  scenario.cc
  scene.cc
  scene_builder.cc
  scene_generator.cc
  scene_preview.cc
  semantic_class.cc
  sensor_model.cc
  test_scenes.cc
  texture.cc
  texture_avx512.cc
  sensor_model_avx512.cc
)
target_include_directories(vilivo_sim PUBLIC ${PROJECT_SOURCE_DIR})
# Renderer::Impl and OsMesaRenderer::Impl hold types of the file's anonymous namespace: compiled on its own, not in a
# unity file (where GCC would warn -Wsubobject-linkage).
set_source_files_properties(renderer.cc osmesa_renderer.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# renderer.cc has AVX-512 twins of some steps (function target attributes): no FMA contraction.
set_source_files_properties(renderer.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# The AVX-512 files (vilivo/core/avx512.h): their VILIVO_AVX512_BEGIN region must not reach the files a
# unity build would put after them. GCC 12's avx512fintrin.h trips -Wuninitialized on its own _mm512_undefined_* (GCC bug 105593,
# fixed in GCC 13): silenced for these files only. No contraction into FMA (which the AVX-512 target
# allows): the SSE2 code it must match rounds every product.
set_source_files_properties(texture_avx512.cc sensor_model_avx512.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON
                            COMPILE_OPTIONS "-ffp-contract=off;$<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized;-Wno-maybe-uninitialized>")
target_link_libraries(vilivo_sim
  PUBLIC vilivo_core vilivo_dataset Eigen3::Eigen opencv_core
  PRIVATE yaml-cpp embree PkgConfig::OSMESA TinyGLTF::TinyGLTF TBB::tbb nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc)
target_include_directories(vilivo_sim PRIVATE /usr/include/stb)

add_executable(render_preview tools/render_preview.cc)
target_link_libraries(render_preview PRIVATE vilivo_sim opencv_imgcodecs)

if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_sim_bench renderer_bench.cc)
  target_link_libraries(vilivo_sim_bench PRIVATE vilivo_sim embree benchmark::benchmark)
  add_executable(vilivo_writer_bench dataset_writer_bench.cc)
  target_link_libraries(vilivo_writer_bench PRIVATE vilivo_sim TBB::tbb opencv_imgcodecs benchmark::benchmark)
endif()

# glTF scenes: the loader decodes textures with stb_image (libstb, which tinygltf uses too).
target_link_libraries(vilivo_sim PRIVATE stb)
vilivo_add_test(vilivo_sim_scene_test
  SOURCES gltf_loader_test.cc scene_builder_test.cc
  LIBS vilivo_sim opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
if(VILIVO_BUILD_FUZZERS)
  add_executable(gltf_loader_fuzz gltf_loader_fuzz.cc)
  target_link_libraries(gltf_loader_fuzz PRIVATE vilivo_sim)
  target_compile_options(gltf_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(gltf_loader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

vilivo_add_test(vilivo_sim_render_test
  SOURCES renderer_test.cc sensor_model_test.cc texture_test.cc
  LIBS vilivo_sim TBB::tbb)

# The two backends against each other on the committed scenes.
vilivo_add_test(vilivo_sim_crosscheck_test
  SOURCES render_comparison_test.cc
  LIBS vilivo_sim)

vilivo_add_test(vilivo_sim_scenario_test
  SOURCES ackermann_path_test.cc can_model_test.cc scenario_test.cc scene_preview_test.cc
  LIBS vilivo_sim)
vilivo_add_test(vilivo_sim_dataset_test
  SOURCES dataset_writer_test.cc
  LIBS vilivo_sim vilivo_dataset nlohmann_json::nlohmann_json opencv_imgcodecs)
# Kills a real `vilivo sim` run and resumes it (the CLI target is defined in cli/).
vilivo_add_test(vilivo_sim_resume_test SOURCES dataset_resume_test.cc LIBS vilivo_core)
if(TARGET vilivo_sim_resume_test)
  target_compile_definitions(vilivo_sim_resume_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  add_dependencies(vilivo_sim_resume_test vilivo_cli)
endif()
