# Benchmarks: separate executables, never part of the test run.
add_executable(bench_analyse bench_analyse.cpp)
target_link_libraries(bench_analyse PRIVATE segheap_report segheap_synth benchmark::benchmark opencv_imgcodecs opencv_imgproc)
set_target_properties(bench_analyse PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE segheap_scenario segheap_dem)
set_target_properties(bench_memory PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)


add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE segheap_scenario segheap_dem segheap_snapshot)
set_target_properties(bench_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

add_executable(photo_bias photo_bias.cpp)
target_link_libraries(photo_bias PRIVATE opencv_core opencv_imgcodecs)
set_target_properties(photo_bias PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
