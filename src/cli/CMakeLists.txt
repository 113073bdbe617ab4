add_executable(segheap
  main.cpp
  cmd_analyse.cpp
  cmd_sample.cpp
  cmd_demo.cpp
  cmd_simulate.cpp
  cmd_shape.cpp
  cmd_render.cpp
  cmd_layers.cpp
  cmd_compare.cpp
  cmd_repose.cpp
  cmd_liggghts.cpp
  cmd_calibrate.cpp
  cmd_study.cpp
  cmd_report.cpp)
target_link_libraries(segheap PRIVATE segheap_image_encode segheap_study segheap_report segheap_synth segheap_render segheap_scenario segheap_snapshot segheap_dem CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(segheap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
