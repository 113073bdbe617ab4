#include "scenario/shape_file.hpp"

#include "geometry/clump_fit.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/text.hpp"
#include "geometry/clump_mass.hpp"
#include "scenario/scenario_files.hpp"
#include "scenario/toml_reader.hpp"

namespace scenario {

ShapeFile load_shape_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw core::InputError(file, "no such shape file");
  const toml::table root = parse(core::read_text_file(file, file), file);
  TableReader r(root, file, "");
  ShapeFile s;
  s.name = r.text("name", path.stem().string());
  s.material = r.text("material", "");
  s.spheres = r.spheres("spheres");
  r.node("description");  // free text, allowed
  r.reject_unknown();
  require_one_body(s.spheres, r.where("spheres"), "its spheres");
  return s;
}

void require_one_body(const std::vector<geometry::Sphere>& spheres, const std::string& where, const std::string& what) {
  std::size_t apart = 0;
  if (const std::size_t pieces = geometry::connected_pieces(spheres, &apart); pieces > 1)
    throw core::InputError(where, what + " form " + std::to_string(pieces) + " separate bodies (sphere " + std::to_string(apart + 1) +
                                      " overlaps nothing joined to sphere 1); a clump's spheres must overlap into one");
}

std::string shape_report(const ShapeFile& shape, double density) {
  const auto p = geometry::union_mass_properties(shape.spheres);
  double sum_volume = 0;
  for (const auto& s : shape.spheres) sum_volume += 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
  const double d_eq = std::cbrt(6 * p.volume / M_PI);
  Eigen::Vector3d ext = p.extents;
  std::sort(ext.data(), ext.data() + 3);  // S <= I <= L
  std::ostringstream o;
  char line[256];
  o << "shape " << shape.name << ": " << shape.spheres.size() << " sphere(s)\n";
  std::snprintf(line, sizeof line, "  union volume          %.6e m³ (sum of spheres %.6e, overlap %.1f %%)\n", p.volume,
                sum_volume, 100 * (sum_volume - p.volume) / sum_volume);
  o << line;
  std::snprintf(line, sizeof line, "  volume-equivalent d   %.1f µm\n", d_eq * 1e6);
  o << line;
  std::snprintf(line, sizeof line, "  centre of mass        [%.3f, %.3f, %.3f] µm (input frame)\n", p.centre_of_mass.x() * 1e6,
                p.centre_of_mass.y() * 1e6, p.centre_of_mass.z() * 1e6);
  o << line;
  std::snprintf(line, sizeof line, "  mass at %.0f kg/m³    %.6e kg\n", density, p.volume * density);
  o << line;
  std::snprintf(line, sizeof line, "  principal inertia     [%.6e, %.6e, %.6e] kg m²\n", p.principal_inertia.x() * density,
                p.principal_inertia.y() * density, p.principal_inertia.z() * density);
  o << line;
  std::snprintf(line, sizeof line, "  principal extents     L %.1f, I %.1f, S %.1f µm; elongation I/L %.3f, flatness S/I %.3f\n",
                ext[2] * 1e6, ext[1] * 1e6, ext[0] * 1e6, ext[1] / ext[2], ext[0] / ext[1]);
  o << line;
  const double area = geometry::union_surface_area(shape.spheres);
  std::snprintf(line, sizeof line, "  surface area          %.6e m²; Wadell sphericity %.3f\n", area,
                std::cbrt(M_PI) * std::pow(6 * p.volume, 2.0 / 3.0) / area);
  o << line;
  if (p.cell > 0) {
    std::snprintf(line, sizeof line, "  integration           voxel grid, cell %.2f µm\n", p.cell * 1e6);
    o << line;
  }
  return o.str();
}

std::string shape_file_toml(const ShapeFile& shape, const std::string& header) {
  std::ostringstream o;
  std::istringstream h(header);
  for (std::string l; std::getline(h, l);) o << "# " << l << "\n";
  o << "name = \"" << shape.name << "\"\n";
  if (!shape.material.empty()) o << "material = \"" << shape.material << "\"\n";
  o << "spheres = [  # x, y, z, r in metres, principal frame (centre of mass at the origin)\n";
  char line[160];
  for (const auto& sp : shape.spheres) {
    std::snprintf(line, sizeof line, "  [%.9e, %.9e, %.9e, %.9e],\n", sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius);
    o << line;
  }
  o << "]\n";
  return o.str();
}

}  // namespace scenario
