add_library(segheap_core
  error.cpp
  atomic_file.cpp
  read_file.cpp
  text.cpp
  assets.cpp
  process.cpp
  huge_pages.cpp
  folder_lock.cpp
  sha256.cpp
  invocation.cpp)
target_include_directories(segheap_core PUBLIC ${PROJECT_SOURCE_DIR}/src)

# PNG and JPEG writing (libpng, libjpeg) for every stage that writes pictures; apart from
# segheap_core so that the DEM and the scenario reader need no image library
add_library(segheap_image_encode image_encode.cpp)
target_include_directories(segheap_image_encode PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_image_encode PUBLIC segheap_core opencv_core PRIVATE ZLIB::ZLIB JPEG::JPEG OpenMP::OpenMP_CXX)
