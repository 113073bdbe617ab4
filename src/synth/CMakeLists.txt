# Photo-like synthetic heap images with exactly known ground truth (sample_images/, tests, bench).
add_library(segheap_synth synthetic_heap.cpp render_truth.cpp)
target_include_directories(segheap_synth PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_synth
  PUBLIC segheap_analysis segheap_render opencv_core
  PRIVATE opencv_imgproc segheap_image_encode nlohmann_json::nlohmann_json)
