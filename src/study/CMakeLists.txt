add_library(segheap_study
  fit.cpp
  replicas.cpp
  run_set.cpp
  heap_angle.cpp
  calibrate_rolling.cpp
  calibrate_clumps.cpp
  study_file.cpp
  study.cpp)
target_include_directories(segheap_study PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_study
  PUBLIC segheap_report segheap_scenario segheap_analysis segheap_core
  PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen tomlplusplus::tomlplusplus segheap_image_encode opencv_imgproc)
