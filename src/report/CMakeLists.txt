add_library(segheap_report
  analysis_report.cpp
  concentration_map.cpp
  gnuplot.cpp
  layers_report.cpp
  comparison.cpp
  index_json.cpp
  html.cpp
  svg_chart.cpp
  html_report.cpp)
target_include_directories(segheap_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_report
  PUBLIC segheap_analysis
  PRIVATE segheap_image_encode opencv_imgproc nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
