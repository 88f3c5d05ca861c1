# The simulator, in rooms that follow its data flow, one library each (each room's own
# CMakeLists.txt); vilivo_sim is all of them, for the program and the experiment layer.
#   scene/       glTF loading, the scene, its builder and generator, semantic classes
#   render/      fisheye rays, Embree and OSMesa, textures, the sensor, the frame renderer
#   perturbation/ what goes wrong on a car: camera mounts, dropouts, exposure, CAN timing, slip
#   trajectory/  scenarios, the Ackermann path, the CAN model, collisions
#   dataset/     the dataset writer and the rendered sequence (a FrameSource)
#   preview/     authoring checks: the top-down preview and the two renderers' cross-check
# sim/ may use vilivo/core (cameras, rigs) and the dataset contract (vilivo/dataset), never the
# odometry: scripts/check_layers.cmake fails the build otherwise.
add_subdirectory(scene)
add_subdirectory(render)
add_subdirectory(perturbation)
add_subdirectory(trajectory)
add_subdirectory(dataset)
add_subdirectory(preview)

add_library(vilivo_sim INTERFACE)
target_link_libraries(vilivo_sim INTERFACE vilivo_sim_scene vilivo_sim_render vilivo_sim_perturbation vilivo_sim_trajectory
                                           vilivo_sim_dataset vilivo_sim_preview)
