// ParaView output: one VTK XML PolyData file (.vtp) per snapshot, one point per sphere with
// its radius, body id, material and velocity; a .pvd collection ties them into a series.
// In ParaView: open the .pvd, then Glyph (Sphere, scale by "radius", factor 2).
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "snapshot/snapshot.hpp"

namespace snapshot {

std::string to_vtp(const Snapshot& s);

class VtkSeries {
 public:
  explicit VtkSeries(std::filesystem::path dir, std::string stem = "spheres");
  // Writes STEM_NNNNNN.vtp and rewrites STEM.pvd to list every file so far (both atomically).
  void add(const Snapshot& s);
  std::filesystem::path pvd() const { return dir_ / (stem_ + ".pvd"); }
  const std::vector<std::pair<double, std::string>>& files() const { return files_; }
  void restore(std::vector<std::pair<double, std::string>> files) { files_ = std::move(files); }

 private:
  std::filesystem::path dir_;
  std::string stem_;
  std::vector<std::pair<double, std::string>> files_;
};

}  // namespace snapshot
