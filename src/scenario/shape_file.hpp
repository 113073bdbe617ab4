// Shape files (assets/clumps/*.toml): a named set of spheres, and `segheap shape info`.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/clump_mass.hpp"

namespace scenario {

struct ShapeFile {
  std::string name;
  std::string material;                  // may be empty (the scenario names it)
  std::vector<geometry::Sphere> spheres; // as written (any frame)
};

// Reads `name`, optional `material`, and `spheres = [[x, y, z, r], ...]` (metres); the
// spheres must form one body (require_one_body).
ShapeFile load_shape_file(const std::filesystem::path& file);

// A clump's spheres must overlap into one body; otherwise InputError(where, what + which
// sphere stands apart).
void require_one_body(const std::vector<geometry::Sphere>& spheres, const std::string& where, const std::string& what);

// A human-readable report of a shape's union mass properties and shape descriptors
// (volume, centre of mass, principal inertia, Zingg ratios, Wadell sphericity).
std::string shape_report(const ShapeFile& shape, double density);

// The shape as a shape file: `header` lines become the leading # comment.
std::string shape_file_toml(const ShapeFile& shape, const std::string& header);

}  // namespace scenario
