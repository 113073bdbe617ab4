// Snapshots (.snap): decoded (with a valid checksum appended, see fuzz_support.hpp), then read
// as `layers`, `repose` and `render` read them: species of each material, each shape's size.
#include "fuzz_support.hpp"
#include "snapshot/snapshot.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = fuzz::with_checksum(data, size);
  fuzz::expect_clean_errors([&] {
    const snapshot::Snapshot s = snapshot::decode(bytes, "heap.snap");
    (void)snapshot::material_species(s);
    for (std::size_t k = 0; k < s.shapes.size(); ++k) (void)snapshot::volume_equivalent_diameter(s, k);
    (void)snapshot::encode(s);
  });
  return 0;
}
