#include "render/screen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace render {

ScreenScene project(const SceneFrame& frame) {
  const Camera& c = frame.camera;
  const double s = c.px_per_m();
  ScreenScene out;
  out.width = c.width();
  out.height = c.height();
  out.spheres.reserve(frame.spheres.size());
  const bool back = c.view == View::Back;
  float near = std::numeric_limits<float>::infinity(), far = -near;
  for (const auto& sp : frame.spheres) {
    ScreenSphere q;
    q.x = static_cast<float>(back ? (c.x_max - sp.centre[0]) * s : (sp.centre[0] - c.x_min) * s);
    q.y = static_cast<float>((sp.centre[2] - c.z_min) * s);
    q.depth = static_cast<float>(back ? (c.y_max - sp.centre[1]) * s : (sp.centre[1] - c.y_min) * s);
    q.r = static_cast<float>(sp.radius * s);
    q.species = sp.species;
    near = std::min(near, q.depth - q.r);
    far = std::max(far, q.depth + q.r);
    out.spheres.push_back(q);
  }
  if (c.view == View::Mid) out.clip = static_cast<float>((c.cut_y - c.y_min) * s);
  if (out.spheres.empty()) near = 0, far = 1;
  const float pad = 1.0f + 1e-3f * (far - near);
  out.near = near - pad;
  out.far = far + pad;
  return out;
}

CullStats cull_hidden(ScreenScene& scene) {
  CullStats st;
  auto& sp = scene.spheres;
  st.before = sp.size();
  if (sp.empty()) return st;
  // grid cells about half a typical radius wide, so a sphere wholly covers several
  std::vector<float> radii;
  for (std::size_t i = 0; i < sp.size(); i += std::max<std::size_t>(1, sp.size() / 1024)) radii.push_back(sp[i].r);
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const float g = std::clamp(std::floor(radii[radii.size() / 2] * 0.6f), 1.0f, 64.0f);
  st.grid_px = g;
  const int gw = static_cast<int>(std::ceil(scene.width / g)), gh = static_cast<int>(std::ceil(scene.height / g));
  const float clip = scene.clip;
  std::vector<float> occ(static_cast<std::size_t>(gw) * gh, std::numeric_limits<float>::infinity());
  auto cell_range = [&](const ScreenSphere& s, int& i0, int& i1, int& j0, int& j1) {
    i0 = std::max(0, static_cast<int>(std::floor((s.x - s.r) / g)));
    i1 = std::min(gw - 1, static_cast<int>(std::floor((s.x + s.r) / g)));
    j0 = std::max(0, static_cast<int>(std::floor((s.y - s.r) / g)));
    j1 = std::min(gh - 1, static_cast<int>(std::floor((s.y + s.r) / g)));
    return i0 <= i1 && j0 <= j1;
  };
  // Pass 1: per cell, the nearest depth any sphere is certain to have over the whole cell.
  // A sphere's front surface is deepest over a cell at the cell's farthest corner.
  for (const auto& s : sp) {
    int i0, i1, j0, j1;
    if (!cell_range(s, i0, i1, j0, j1)) continue;
    const float r2 = s.r * s.r;
    for (int j = j0; j <= j1; ++j) {
      const float dy = std::max(std::fabs(j * g - s.y), std::fabs((j + 1) * g - s.y));
      for (int i = i0; i <= i1; ++i) {
        const float dx = std::max(std::fabs(i * g - s.x), std::fabs((i + 1) * g - s.x));
        const float d2 = dx * dx + dy * dy;
        if (d2 >= r2) continue;
        const float h = std::sqrt(r2 - d2);
        if (s.depth + h <= clip) continue;  // wholly in front of the cut over this cell
        float& o = occ[static_cast<std::size_t>(j) * gw + i];
        o = std::min(o, std::max(clip, s.depth - h));
      }
    }
  }
  // Pass 2: keep a sphere if some cell it touches is not certainly covered by something nearer.
  std::vector<unsigned char> keep(sp.size(), 0);
#pragma omp parallel for schedule(static, 4096)
  for (std::size_t k = 0; k < sp.size(); ++k) {
    const auto& s = sp[k];
    if (s.depth + s.r <= clip) continue;
    int i0, i1, j0, j1;
    if (!cell_range(s, i0, i1, j0, j1)) continue;
    const float nearest = std::max(clip, s.depth - s.r);
    bool visible = false;
    for (int j = j0; j <= j1 && !visible; ++j)
      for (int i = i0; i <= i1; ++i)
        if (!(occ[static_cast<std::size_t>(j) * gw + i] < nearest)) {
          visible = true;
          break;
        }
    keep[k] = visible;
  }
  std::size_t n = 0;
  for (std::size_t k = 0; k < sp.size(); ++k)
    if (keep[k]) sp[n++] = sp[k];
  sp.resize(n);
  st.kept = n;
  return st;
}

}  // namespace render
