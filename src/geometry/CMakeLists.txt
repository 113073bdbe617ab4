add_library(segheap_geometry clump_mass.cpp clump_fit.cpp mesh.cpp)
target_include_directories(segheap_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_geometry PUBLIC segheap_core Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX)
