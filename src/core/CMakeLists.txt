add_library(segheap_core
  error.cpp
  atomic_file.cpp
  text.cpp
  assets.cpp
  process.cpp
  folder_lock.cpp
  sha256.cpp
  invocation.cpp)
target_include_directories(segheap_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
