# vilivo_sim_preview: authoring checks of a scenario: the scene from above with the path and the
# vehicle's footprints, and the Embree and OSMesa renderers against each other; render_preview,
# a small program that renders one camera of a test scene.
add_library(vilivo_sim_preview
  render_comparison.cc
  scene_preview.cc
)
target_include_directories(vilivo_sim_preview PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vilivo_sim_preview
  PUBLIC vilivo_sim_dataset vilivo_sim_trajectory vilivo_sim_render vilivo_sim_scene vilivo_core opencv_core
  PRIVATE opencv_imgcodecs opencv_imgproc)

add_executable(render_preview render_preview.cc)
target_link_libraries(render_preview PRIVATE vilivo_sim_render vilivo_sim_scene opencv_imgcodecs)

vilivo_add_test(vilivo_sim_preview_test SOURCES scene_preview_test.cc LIBS vilivo_sim_preview)
# The two backends against each other on the committed scenes.
vilivo_add_test(vilivo_sim_crosscheck_test SOURCES render_comparison_test.cc LIBS vilivo_sim_preview)
