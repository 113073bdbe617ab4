# libOSMesa is opened at run time (osmesa_library.cpp), not linked: only its header is needed
# here, and the package depends on libosmesa6 by name (packaging.cmake)
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
add_library(segheap_render scene_frame.cpp screen.cpp osmesa_library.cpp osmesa_renderer.cpp photo_style.cpp sidecar.cpp
  render_file.cpp)
target_include_directories(segheap_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_render
  PUBLIC segheap_core segheap_snapshot opencv_core Eigen3::Eigen
  PRIVATE ${CMAKE_DL_LIBS} opencv_imgproc segheap_image_encode nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
