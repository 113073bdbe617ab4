#include "analysis/snapshot_bodies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace analysis {

SnapshotBodies snapshot_bodies(const snapshot::Snapshot& snap) {
  SnapshotBodies out;
  const auto species = snapshot::material_species(snap);
  for (std::size_t m = 0; m < snap.materials.size(); ++m)
    if (species[m] >= 0) out.names.push_back(snap.materials[m].name);
  std::vector<double> radius(snap.shapes.size());
  for (std::size_t s = 0; s < snap.shapes.size(); ++s) radius[s] = snapshot::volume_equivalent_diameter(snap, s) / 2;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
  for (const auto& b : snap.bodies) {
    CountedBody c;
    c.x = b.position[0], c.y = b.position[1], c.z = b.position[2];
    c.radius = radius[b.shape];
    c.species = static_cast<std::uint32_t>(species[snap.shapes[b.shape].material]);
    out.bodies.push_back(c);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], b.position[k] - c.radius), hi[k] = std::max(hi[k], b.position[k] + c.radius);
  }
  if (snap.has_container) {
    out.has_container = true;
    out.x_min = snap.container_min[0], out.x_max = snap.container_max[0];
    out.y_min = snap.container_min[1], out.y_max = snap.container_max[1];
    out.floor_z = snap.container_min[2];
  } else if (!snap.bodies.empty()) {
    out.x_min = lo[0], out.x_max = hi[0], out.y_min = lo[1], out.y_max = hi[1], out.floor_z = std::min(0.0, lo[2]);
  }
  return out;
}

}  // namespace analysis

namespace analysis {

BodyRepose snapshot_repose(const SnapshotBodies& sb) {
  BodyRepose out;
  out.bodies = sb.bodies.size();
  if (sb.bodies.empty() || !(sb.x_max > sb.x_min)) return out;
  std::vector<const CountedBody*> all;
  for (const auto& b : sb.bodies) all.push_back(&b);
  const FreeSurface surface = free_surface(all, sb.x_min, sb.x_max);
  for (std::size_t c = 0; c < surface.top.size(); ++c) {
    const double h = surface.top[c];
    out.x_mm.push_back((c + 0.5) * surface.column * 1000);
    out.h_mm.push_back(std::isfinite(h) ? (h - sb.floor_z) * 1000 : std::numeric_limits<double>::quiet_NaN());
  }
  out.repose = angle_of_repose(out.x_mm, out.h_mm, 0.0, (sb.x_max - sb.x_min) * 1000);
  // bulk packing: bodies whose centre is a mean diameter or more below their column's top
  const double diameter = surface.column;  // (free_surface's columns are one mean diameter wide)
  const double depth = sb.y_max - sb.y_min;
  double region = 0, solid = 0;
  for (std::size_t c = 0; c < surface.top.size(); ++c) {
    // (the last column may reach past the wall: only its part inside counts)
    const double width = std::clamp(sb.x_max - sb.x_min - double(c) * surface.column, 0.0, surface.column);
    if (std::isfinite(surface.top[c])) region += width * depth * std::max(surface.top[c] - sb.floor_z - diameter, 0.0);
  }
  for (const auto& b : sb.bodies) {
    const auto c = static_cast<std::ptrdiff_t>(std::floor((b.x - sb.x_min) / surface.column));
    if (c < 0 || c >= std::ptrdiff_t(surface.top.size()) || !std::isfinite(surface.top[std::size_t(c)])) continue;
    if (b.z <= surface.top[std::size_t(c)] - diameter) solid += 4.0 / 3.0 * M_PI * b.radius * b.radius * b.radius;
  }
  if (region > 0 && depth > 0) out.packing_fraction = solid / region;
  return out;
}

}  // namespace analysis
