#include "render/screen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>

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
  const int w = scene.width, h = scene.height;
  const float clip = scene.clip;
  // a sphere within eps of the nearest surface at a pixel centre is kept (the GL depth test
  // resolves 2^-24 of the range; CPU and GPU square roots differ by far less than eps)
  const float eps = 1e-5f * (scene.far - scene.near);
  // visits the pixel centres a sphere covers, with its visible depth there (front surface,
  // or the cut plane where the sphere straddles it)
  auto for_pixels = [&](const ScreenSphere& s, auto&& visit) {
    const int y0 = std::max(0, static_cast<int>(std::ceil(s.y - s.r - 0.5f)));
    const int y1 = std::min(h - 1, static_cast<int>(std::floor(s.y + s.r - 0.5f)));
    const float r2 = s.r * s.r;
    for (int j = y0; j <= y1; ++j) {
      const float dy = j + 0.5f - s.y, rem = r2 - dy * dy;
      if (rem < 0) continue;
      const float half = std::sqrt(rem);
      const int x0 = std::max(0, static_cast<int>(std::ceil(s.x - half - 0.5f)));
      const int x1 = std::min(w - 1, static_cast<int>(std::floor(s.x + half - 0.5f)));
      for (int i = x0; i <= x1; ++i) {
        const float dx = i + 0.5f - s.x, d2 = dx * dx + dy * dy;
        if (d2 > r2) continue;
        const float hh = std::sqrt(r2 - d2);
        if (s.depth + hh <= clip) continue;
        if (visit(static_cast<std::size_t>(j) * w + i, std::max(clip, s.depth - hh))) return;
      }
    }
  };
  // Pass 1: a CPU depth buffer of pixel centres; each thread owns a band of rows.
  std::vector<float> zbuf(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    const float band_lo = float(h) * t / threads, band_hi = float(h) * (t + 1) / threads;
    const std::size_t px_lo = static_cast<std::size_t>(std::ceil(band_lo - 0.5f)) * w;
    const std::size_t px_hi = static_cast<std::size_t>(std::ceil(band_hi - 0.5f)) * w;
    for (const auto& s : sp) {
      if (s.y + s.r < band_lo - 1 || s.y - s.r > band_hi + 1) continue;
      for_pixels(s, [&](std::size_t px, float z) {
        if (px >= px_lo && px < px_hi) zbuf[px] = std::min(zbuf[px], z);
        return false;
      });
    }
  }
  // Pass 2: keep the spheres that are nearest (within eps) at one pixel centre at least.
  std::vector<unsigned char> keep(sp.size(), 0);
#pragma omp parallel for schedule(dynamic, 4096)
  for (std::size_t k = 0; k < sp.size(); ++k)
    for_pixels(sp[k], [&](std::size_t px, float z) { return keep[k] = z <= zbuf[px] + eps; });
  std::size_t n = 0;
  for (std::size_t k = 0; k < sp.size(); ++k)
    if (keep[k]) sp[n++] = sp[k];
  sp.resize(n);
  st.kept = n;
  return st;
}

}  // namespace render
