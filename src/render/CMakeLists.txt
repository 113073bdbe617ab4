# libOSMesa alone: with libGL also linked the gl* calls go to glvnd and render black
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
add_library(segheap_render scene_frame.cpp screen.cpp osmesa_renderer.cpp photo_style.cpp sidecar.cpp render_file.cpp)
target_include_directories(segheap_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_render
  PUBLIC segheap_core segheap_snapshot opencv_core Eigen3::Eigen
  PRIVATE ${OSMESA_LIBRARY} opencv_imgproc segheap_image_encode nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
