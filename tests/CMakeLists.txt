# Tests of the `vilivo` program as a whole, and (issue 8) end-to-end tests on rendered sequences.
vilivo_add_test(vilivo_cli_test SOURCES cli_test.cc LABEL cli)
if(TARGET vilivo_cli_test)
  target_compile_definitions(vilivo_cli_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  target_include_directories(vilivo_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(vilivo_cli_test vilivo_cli)
endif()
# The front end on rendered frames (issue 5).
vilivo_add_test(vilivo_frontend_sim_test SOURCES frontend_test.cc LIBS vilivo_frontend vilivo_sim opencv_imgcodecs)
vilivo_add_test(vilivo_frontend_cli_test SOURCES frontend_cli_test.cc
  LIBS vilivo_frontend vilivo_sim opencv_imgcodecs nlohmann_json::nlohmann_json)
if(TARGET vilivo_frontend_cli_test)
  target_compile_definitions(vilivo_frontend_cli_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  add_dependencies(vilivo_frontend_cli_test vilivo_cli)
endif()
# Real images and a surround-view tool's calibration from ../shared (issue 22; skipped without it).
vilivo_add_test(vilivo_real_data_test SOURCES real_data_test.cc LIBS vilivo_core opencv_imgcodecs nlohmann_json::nlohmann_json LABEL cli)
if(TARGET vilivo_real_data_test)
  target_compile_definitions(vilivo_real_data_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  target_include_directories(vilivo_real_data_test PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(vilivo_real_data_test vilivo_cli)
endif()
# A workshop calibration on rendered images of a checkerboard cloth (issue 22).
vilivo_add_test(vilivo_calibration_cloth_test SOURCES calibration_cloth_test.cc
  LIBS vilivo_frontend vilivo_sim opencv_calib3d opencv_imgproc opencv_imgcodecs)
# A recording imported into the dataset format and run (issue 22).
vilivo_add_test(vilivo_dataset_import_test SOURCES dataset_import_test.cc LIBS vilivo_core LABEL cli)
if(TARGET vilivo_dataset_import_test)
  target_compile_definitions(vilivo_dataset_import_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  target_include_directories(vilivo_dataset_import_test PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(vilivo_dataset_import_test vilivo_cli)
endif()
# End to end (issue 8): rendered sequences through the odometry, every mode, and determinism.
find_package(TBB REQUIRED)
vilivo_add_test(vilivo_e2e_test SOURCES e2e_test.cc LIBS vilivo_experiment vilivo_sim TBB::tbb LABEL e2e)
# The shipped ONNX free-space model on the committed scenes (issue 10).
vilivo_add_test(vilivo_segmenter_test SOURCES segmenter_test.cc LIBS vilivo_experiment vilivo_sim)
# The bad-input corpus (issue 23): tests/data/bad/cases.tsv and damaged datasets through the program.
vilivo_add_test(vilivo_bad_input_test SOURCES bad_input_test.cc LABEL cli)
if(TARGET vilivo_bad_input_test)
  target_compile_definitions(vilivo_bad_input_test PRIVATE VILIVO_CLI="$<TARGET_FILE:vilivo_cli>")
  target_include_directories(vilivo_bad_input_test PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(vilivo_bad_input_test vilivo_cli)
  # ctest learns the cases when the binary is built (gtest_discover_tests): a changed cases.tsv
  # rebuilds it, so that no new case goes unrun.
  set_property(TARGET vilivo_bad_input_test APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/bad/cases.tsv)
endif()
# The Snakemake workflow (issue 24): the ci study end to end, and the cluster profiles checked.
add_test(NAME Workflow.TheCiStudyEndToEnd
         COMMAND bash ${PROJECT_SOURCE_DIR}/workflow/test_workflow.sh $<TARGET_FILE:vilivo_cli> all)
add_test(NAME Workflow.TheClusterProfilesParse
         COMMAND bash ${PROJECT_SOURCE_DIR}/workflow/test_workflow.sh $<TARGET_FILE:vilivo_cli> profiles)
set_tests_properties(Workflow.TheCiStudyEndToEnd Workflow.TheClusterProfilesParse PROPERTIES
  LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 600)
# A scenario's perturbations through the renderer, the dataset and the odometry (issue 25).
vilivo_add_test(vilivo_perturbation_test SOURCES perturbation_test.cc LIBS vilivo_experiment vilivo_sim TBB::tbb)
# A scenario's moving actors through the renderer and the dataset (issue 25).
vilivo_add_test(vilivo_actors_test SOURCES actors_test.cc LIBS vilivo_sim)
