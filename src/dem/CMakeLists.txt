# The DEM engine: no OpenCV, no OSMesa (DESIGN.md).
add_library(segheap_dem model.cpp state.cpp neighbours.cpp mesh_contacts.cpp factory.cpp step.cpp simulation.cpp)
target_include_directories(segheap_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_dem PUBLIC segheap_core segheap_geometry Eigen3::Eigen OpenMP::OpenMP_CXX)
