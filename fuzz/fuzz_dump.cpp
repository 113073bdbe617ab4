// LIGGGHTS dumps, as `import liggghts` reads them: `dump custom` text, or `dump custom/vtk`
// legacy VTK (told from the first line, as the reader does).
#include "fuzz_support.hpp"
#include "snapshot/liggghts_dump.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool vtk = size >= 5 && std::string(reinterpret_cast<const char*>(data), 5) == "# vtk";
  const auto file = fuzz::scratch_file(vtk ? "dump_100.vtk" : "dump.liggghts", data, size);
  fuzz::expect_clean_errors([&] { (void)snapshot::read_dump(file); });
  return 0;
}
