add_library(segheap_analysis
  colour_profile.cpp
  segmentation.cpp
  auto_profile.cpp
  lighting.cpp
  image_io.cpp
  jpeg_decode.cpp
  guided_colour.cpp
  png_decode.cpp
  tiff_decode.cpp
  calibration.cpp
  box_corners.cpp
  heap_mask.cpp
  colour_unmix.cpp
  grey_levels.cpp
  transparent_split.cpp
  jpeg_colour.cpp
  concentration_stats.cpp
  square_bins.cpp
  random_mixture.cpp
  mixing_indices.cpp
  offset_spread.cpp
  grid_offsets.cpp
  layer_bins.cpp
  snapshot_bodies.cpp
  repose.cpp
  pipeline.cpp)
target_include_directories(segheap_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(segheap_analysis
  PUBLIC segheap_core segheap_snapshot opencv_core opencv_imgproc
  PRIVATE segheap_image_encode JPEG::JPEG PNG::PNG TIFF::TIFF GSL::gsl tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
