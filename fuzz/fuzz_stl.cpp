// STL wall meshes (binary or ASCII, told from the content), as a scenario's `mesh` walls load them.
#include "fuzz_support.hpp"
#include "geometry/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = fuzz::scratch_file("wall.stl", data, size);
  fuzz::expect_clean_errors([&] { (void)geometry::load_stl(file, 0.001); });
  return 0;
}
