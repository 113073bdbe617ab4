add_library(segheap_scenario scenario.cpp shape_file.cpp variant.cpp)
target_include_directories(segheap_scenario PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_scenario PUBLIC segheap_dem segheap_geometry PRIVATE tomlplusplus::tomlplusplus)
