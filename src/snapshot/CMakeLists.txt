add_library(segheap_snapshot snapshot.cpp from_state.cpp vtk.cpp checkpoint.cpp
  liggghts_map.cpp liggghts_export.cpp liggghts_dump.cpp liggghts_import.cpp)
target_include_directories(segheap_snapshot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_snapshot PUBLIC segheap_core segheap_dem PRIVATE segheap_geometry nlohmann_json::nlohmann_json)
