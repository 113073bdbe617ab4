add_library(segheap_snapshot snapshot.cpp from_state.cpp vtk.cpp checkpoint.cpp)
target_include_directories(segheap_snapshot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_snapshot PUBLIC segheap_core PRIVATE segheap_dem)
