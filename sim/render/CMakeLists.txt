# vilivo_sim_render: the fisheye rays of a rig's cameras, traced with Embree (the reference, with
# shadows) or rasterised with OSMesa (the cross-check), textures, the sensor model, and the frame
# renderer that drives either.
find_package(embree 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(TBB REQUIRED)

add_library(vilivo_sim_render
  embree_scene.cc
  fisheye_rays.cc
  frame_renderer.cc
  ground_cover.cc
  osmesa_renderer.cc
  renderer.cc
  sensor_model.cc
  texture.cc
)
target_include_directories(vilivo_sim_render PUBLIC ${PROJECT_SOURCE_DIR})
# Renderer::Impl and OsMesaRenderer::Impl hold types of the file's anonymous namespace: compiled on its own, not in a
# unity file (where GCC would warn -Wsubobject-linkage).
set_source_files_properties(osmesa_renderer.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
vilivo_highway_sources(renderer.cc sensor_model.cc texture.cc)
target_link_libraries(vilivo_sim_render
  PUBLIC vilivo_sim_scene vilivo_core Eigen3::Eigen opencv_core
  PRIVATE embree PkgConfig::OSMESA TBB::tbb)

if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_sim_bench renderer_bench.cc)
  target_link_libraries(vilivo_sim_bench PRIVATE vilivo_sim_render embree vilivo_bench_main)
endif()

vilivo_add_test(vilivo_sim_render_test
  SOURCES ground_cover_test.cc renderer_test.cc sensor_model_test.cc texture_test.cc
  LIBS vilivo_sim_render TBB::tbb)
