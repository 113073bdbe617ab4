// Reading LIGGGHTS particle dumps: `dump custom` text files (any number of frames per file)
// and `dump custom/vtk` legacy VTK files (one frame; its step is the number in the name).
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace snapshot {

struct DumpAtom {
  std::int64_t id = 0, mol = 0;  // mol 0 when the dump has no mol column
  int type = 0;
  std::array<double, 3> x{}, v{}, omega{};
  double radius = 0;
};

struct DumpFrame {
  std::int64_t step = 0;
  bool has_mol = false, has_velocity = false, has_omega = false;
  std::vector<DumpAtom> atoms;
};

// Every frame in the file. Throws core::InputError naming the file (and line, for text
// dumps) when it is not a LIGGGHTS particle dump, lacks id/type/x/y/z/radius, or is cut short.
std::vector<DumpFrame> read_dump(const std::filesystem::path& file);

}  // namespace snapshot
