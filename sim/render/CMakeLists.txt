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
  osmesa_renderer.cc
  renderer.cc
  sensor_model.cc
  sensor_model_avx512.cc
  texture.cc
  texture_avx512.cc
)
target_include_directories(vilivo_sim_render PUBLIC ${PROJECT_SOURCE_DIR})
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
target_link_libraries(vilivo_sim_render
  PUBLIC vilivo_sim_scene vilivo_core Eigen3::Eigen opencv_core
  PRIVATE embree PkgConfig::OSMESA TBB::tbb)

if(VILIVO_BUILD_BENCHMARKS)
  add_executable(vilivo_sim_bench renderer_bench.cc)
  target_link_libraries(vilivo_sim_bench PRIVATE vilivo_sim_render embree benchmark::benchmark)
endif()

vilivo_add_test(vilivo_sim_render_test
  SOURCES renderer_test.cc sensor_model_test.cc texture_test.cc
  LIBS vilivo_sim_render TBB::tbb)
