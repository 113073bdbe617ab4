# The DEM engine: no OpenCV, no OSMesa (DESIGN.md).
add_library(segheap_dem model.cpp state.cpp neighbours.cpp mesh_contacts.cpp factory.cpp step.cpp simulation.cpp team.cpp thread_governor.cpp
  ball_rotation.cpp clump_rotation.cpp ball_drift.cpp
  contact_batch.cpp)
target_include_directories(segheap_dem PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_dem PUBLIC segheap_core segheap_geometry Eigen3::Eigen OpenMP::OpenMP_CXX)
# The batched force law (contact_batch.cpp) vectorises only if its guarded divisions may be
# evaluated in every lane (-fno-trapping-math) and sqrt needs no errno; no fused multiply-add,
# so each lane computes exactly what the scalar code would, on any CPU (the same for the
# batched rotations of single-sphere bodies and of clumps, ball_rotation.cpp, clump_rotation.cpp).
set_source_files_properties(contact_batch.cpp ball_rotation.cpp clump_rotation.cpp ball_drift.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno;-ffp-contract=off")
