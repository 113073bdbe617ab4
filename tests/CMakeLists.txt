find_package(GTest REQUIRED)
include(GoogleTest)

# one executable per suite; each gtest case becomes a CTest test with the suite's label
function(segheap_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE segheap_report segheap_synth GTest::gtest_main nlohmann_json::nlohmann_json
                                        opencv_imgcodecs)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

segheap_test(unit_analysis unit
  unit/test_colour_profile.cpp
  unit/test_heap_mask.cpp
  unit/test_segmentation.cpp
  unit/test_colour_unmix.cpp
  unit/test_transparent_split.cpp
  unit/test_grey_levels.cpp
  unit/test_square_bins.cpp
  unit/test_calibration.cpp
  unit/test_random_mixture.cpp
  unit/test_mixing_indices.cpp
  unit/test_report_html.cpp
  unit/test_image_encode.cpp
  unit/test_layer_bins.cpp
  unit/test_repose.cpp
  unit/test_lighting.cpp
  unit/test_jpeg_decode.cpp
  unit/test_guided_colour.cpp
  unit/test_jpeg_colour.cpp
  unit/test_png_decode.cpp
  unit/test_atomic_file.cpp
  unit/test_process.cpp
  unit/test_gnuplot.cpp)

target_link_libraries(unit_analysis PRIVATE ZLIB::ZLIB)  # (the PNG test writes PNGs byte by byte)

segheap_test(unit_study unit
  unit/test_study_fit.cpp
  unit/test_study_replicas.cpp
  unit/test_study_files.cpp)
target_link_libraries(unit_study PRIVATE segheap_study)

segheap_test(pipeline_analyse pipeline
  pipeline/test_exact_images.cpp
  pipeline/test_samples.cpp
  pipeline/test_real_photos.cpp
  pipeline/test_box_corners.cpp)

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_bad_input.sh $<TARGET_FILE:segheap>)
set_tests_properties(cli_bad_input PROPERTIES LABELS pipeline)
add_test(NAME cli_help_and_examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_examples.sh $<TARGET_FILE:segheap>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_help_and_examples PROPERTIES LABELS pipeline)

# DEM physics against analytic answers (validation.md); fast enough for CI
function(segheap_dem_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE segheap_scenario segheap_snapshot segheap_dem GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

segheap_dem_test(validation_dem validation
  validation/test_normal_contact.cpp
  validation/test_tangential_rolling.cpp
  validation/test_clumps.cpp
  validation/test_engine.cpp
  validation/test_per_sphere_skin.cpp
  validation/test_mesh_walls.cpp
  validation/test_factories.cpp)

segheap_dem_test(unit_dem unit
  unit/test_scenario.cpp
  unit/test_scenario_variant.cpp
  unit/test_snapshot.cpp
  unit/test_liggghts.cpp
  unit/test_contact_batch.cpp
  unit/test_rect_wall.cpp
  unit/test_team.cpp
  unit/test_thread_governor.cpp
  unit/test_ball_rotation.cpp unit/test_clump_rotation.cpp)
# the thread team again with sleeping instead of spinning (read once per process)
add_test(NAME unit_team_passive COMMAND unit_dem --gtest_filter=Team.*)
set_tests_properties(unit_team_passive PROPERTIES LABELS unit ENVIRONMENT OMP_WAIT_POLICY=passive)
add_test(NAME cli_simulate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_simulate.sh $<TARGET_FILE:segheap>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_simulate PROPERTIES LABELS pipeline)
add_test(NAME cli_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_resume.sh $<TARGET_FILE:segheap>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_resume PROPERTIES LABELS pipeline RUN_SERIAL TRUE)

# the OSMesa renderer: exact pixels, culling bound, golden images, render -> analyse round trip
add_executable(render_tests render/test_render.cpp)
target_link_libraries(render_tests PRIVATE segheap_synth segheap_render GTest::gtest nlohmann_json::nlohmann_json opencv_imgcodecs)
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(render_tests PROPERTIES LABELS pipeline DISCOVERY_TIMEOUT 60)
add_test(NAME cli_render COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_render.sh $<TARGET_FILE:segheap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_render PROPERTIES LABELS pipeline)
# the process: the restart onto huge pages, and libOSMesa opened only to render
add_test(NAME cli_process COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_process.sh $<TARGET_FILE:segheap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_process PROPERTIES LABELS pipeline)

# a heap-shaped snapshot of clumps, without a DEM run (render benchmark, layers/compare tests)
add_executable(make_heap_snapshot support/make_heap_snapshot.cpp)
target_link_libraries(make_heap_snapshot PRIVATE segheap_snapshot Eigen3::Eigen)
add_test(NAME cli_layers_compare COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_layers_compare.sh $<TARGET_FILE:segheap>
         $<TARGET_FILE:make_heap_snapshot>)
set_tests_properties(cli_layers_compare PROPERTIES LABELS pipeline)
add_test(NAME cli_photo_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_photo_faults.sh $<TARGET_FILE:segheap>
         $<TARGET_FILE:make_heap_snapshot>)
set_tests_properties(cli_photo_faults PROPERTIES LABELS pipeline)
add_test(NAME cli_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_report.sh $<TARGET_FILE:segheap>
         $<TARGET_FILE:make_heap_snapshot> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_report PROPERTIES LABELS pipeline SKIP_RETURN_CODE 77)
add_test(NAME cli_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_install PROPERTIES LABELS pipeline)

# LIGGGHTS interop: export -> mpirun -np 2 liggghts -> import -> render -> analyse (skips when
# liggghts is not installed)
add_test(NAME cli_liggghts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_liggghts.sh $<TARGET_FILE:segheap>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_liggghts PROPERTIES LABELS pipeline SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# segheap vs LIGGGHTS on the same pour: bed height, packing fraction, angle of repose (slow)
add_executable(validation_liggghts validation/test_liggghts_crosscheck.cpp)
target_link_libraries(validation_liggghts PRIVATE segheap_analysis segheap_snapshot GTest::gtest_main Eigen3::Eigen)
target_include_directories(validation_liggghts PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(validation_liggghts PRIVATE SEGHEAP_BIN="$<TARGET_FILE:segheap>")
add_dependencies(validation_liggghts segheap)
gtest_discover_tests(validation_liggghts PROPERTIES LABELS slow RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60 TIMEOUT 1800)

# names that a shell or gnuplot would run, through every command that draws or writes them
add_test(NAME cli_hostile_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_hostile_names.sh $<TARGET_FILE:segheap>)
set_tests_properties(cli_hostile_names PROPERTIES LABELS pipeline)

# calibrate rolling on a tiny heap: outputs, unreachable target, resume, changed scenario, interrupt
add_test(NAME cli_calibrate COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_calibrate.sh $<TARGET_FILE:segheap>)
set_tests_properties(cli_calibrate PROPERTIES LABELS pipeline)

# the shipped tiny study end to end: calibration, views, layers, compare, findings, resume, bad files
add_test(NAME cli_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_study.sh $<TARGET_FILE:segheap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_study PROPERTIES LABELS pipeline)

# a read-only output folder: refused by every writer, nothing in it changed
add_test(NAME cli_readonly COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/cli_readonly.sh $<TARGET_FILE:segheap> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_readonly PROPERTIES LABELS pipeline SKIP_RETURN_CODE 77)
