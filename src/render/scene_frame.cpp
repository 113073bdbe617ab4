#include "render/scene_frame.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace render {

namespace {
// Used for materials whose scenario gave no colour: well separated, none near the dark
// background (Tableau 10 order).
constexpr Rgb kPalette[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}, {148, 103, 189},
                            {140, 86, 75},  {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {127, 127, 127}};
constexpr int kMaxSide = 16384;  // OSMesa's largest buffer side

double rgb_distance(const Rgb& a, const Rgb& b) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
  return std::sqrt(d);
}
}  // namespace

View parse_view(const std::string& text) {
  if (text == "front") return View::Front;
  if (text == "mid") return View::Mid;
  if (text == "back") return View::Back;
  throw core::InputError("--view", "expected front, mid or back, got '" + text + "'");
}

const char* to_string(View v) {
  switch (v) {
    case View::Front: return "front";
    case View::Mid: return "mid";
    case View::Back: return "back";
  }
  return "?";
}

int Camera::width() const { return static_cast<int>(std::ceil((x_max - x_min) * px_per_m() - 1e-6)); }
int Camera::height() const { return static_cast<int>(std::ceil((z_max - z_min) * px_per_m() - 1e-6)); }
std::array<double, 2> Camera::origin_px() const { return {0.0, double(height())}; }

SceneFrame frame_from_snapshot(const snapshot::Snapshot& snap, const FrameOptions& options, const std::string& where) {
  if (!(options.px_per_mm > 0)) throw core::InputError("--px-per-mm", "must be > 0");
  SceneFrame f;
  f.time = snap.time;
  if (options.background) f.background = *options.background;

  // species = materials; diameter = mean volume-equivalent diameter of each material's bodies
  const std::vector<int> species_of = snapshot::material_species(snap);
  for (std::size_t m = 0; m < snap.materials.size(); ++m) {
    if (species_of[m] < 0) continue;
    const auto& mi = snap.materials[m];
    f.species.push_back({mi.name, mi.has_colour ? mi.colour : kPalette[m % std::size(kPalette)], 0.0});
  }
  std::vector<double> d_sum(f.species.size(), 0.0), d_count(f.species.size(), 0.0);
  std::vector<double> shape_d(snap.shapes.size(), 0.0);
  for (std::size_t s = 0; s < snap.shapes.size(); ++s) shape_d[s] = snapshot::volume_equivalent_diameter(snap, s);

  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
  std::size_t n_spheres = 0;
  for (const auto& b : snap.bodies) n_spheres += snap.shapes[b.shape].spheres.size();
  f.spheres.reserve(n_spheres);
  for (const auto& b : snap.bodies) {
    const auto& sh = snap.shapes[b.shape];
    const Eigen::Quaterniond q(b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]);
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const Eigen::Vector3d p(b.position[0], b.position[1], b.position[2]);
    const auto sp = static_cast<std::uint32_t>(species_of[sh.material]);
    d_sum[sp] += shape_d[b.shape];
    d_count[sp] += 1;
    for (const auto& s : sh.spheres) {
      const Eigen::Vector3d c = p + r * Eigen::Vector3d(s[0], s[1], s[2]);
      f.spheres.push_back({{c.x(), c.y(), c.z()}, s[3], sp});
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], c[k] - s[3]), hi[k] = std::max(hi[k], c[k] + s[3]);
    }
  }
  for (std::size_t m = 0; m < f.species.size(); ++m)
    if (d_count[m] > 0) f.species[m].diameter_mm = d_sum[m] / d_count[m] * 1000.0;
  for (const auto& s : f.species)
    if (rgb_distance(s.colour, f.background) < 40)
      throw core::InputError(where, "species '" + s.name + "' is coloured too close to the background; give its "
                                    "[[material]] another colour");

  Camera& c = f.camera;
  c.view = options.view;
  c.px_per_mm = options.px_per_mm;
  if (snap.has_container) {
    f.has_container = true;
    c.x_min = snap.container_min[0], c.x_max = snap.container_max[0];
    c.y_min = snap.container_min[1], c.y_max = snap.container_max[1];
    c.z_min = snap.container_min[2], c.z_max = snap.container_max[2];
  } else {
    if (f.spheres.empty()) throw core::InputError(where, "nothing to render: no bodies and no box");
    c.x_min = lo[0], c.x_max = hi[0], c.y_min = lo[1], c.y_max = hi[1];
    c.z_min = std::min(0.0, lo[2]), c.z_max = hi[2];
  }
  c.cut_y = 0.5 * (c.y_min + c.y_max);
  if (c.width() < 1 || c.height() < 1) throw core::InputError(where, "the view is empty");
  if (c.width() > kMaxSide || c.height() > kMaxSide)
    throw core::InputError("--px-per-mm", "the image would be " + std::to_string(c.width()) + " x " +
                                              std::to_string(c.height()) + " px; the renderer draws at most " +
                                              std::to_string(kMaxSide) + " a side");
  return f;
}

}  // namespace render
