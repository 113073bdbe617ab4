#include "render/screen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>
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

namespace {

constexpr int kTile = 4;  // pixels per side of the tiles whose farthest depth pass 1 keeps

// floor and ceil to int inline (std::floor and std::ceil are library calls without SSE4.1,
// and pass 1 takes four per sphere per thread); exact for |v| < 2^31
inline int floor_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}
inline int ceil_int(float v) {
  const int i = static_cast<int>(v);
  return i + (v > static_cast<float>(i));
}

// Visits the pixel centres of rows [row_lo, row_hi) that a sphere covers, with its visible
// depth there (front surface, or the cut plane where the sphere straddles it); stops when
// visit returns true.
template <class Visit>
void for_pixels(const ScreenSphere& s, int w, int row_lo, int row_hi, float clip, Visit&& visit) {
  const int y0 = std::max(row_lo, ceil_int((s.y - s.r - 0.5f)));
  const int y1 = std::min(row_hi - 1, floor_int((s.y + s.r - 0.5f)));
  const float r2 = s.r * s.r;
  for (int j = y0; j <= y1; ++j) {
    const float dy = j + 0.5f - s.y, rem = r2 - dy * dy;
    if (rem < 0) continue;
    const float half = std::sqrt(rem);
    const int x0 = std::max(0, ceil_int((s.x - half - 0.5f)));
    const int x1 = std::min(w - 1, floor_int((s.x + half - 0.5f)));
    for (int i = x0; i <= x1; ++i) {
      const float dx = i + 0.5f - s.x, d2 = dx * dx + dy * dy;
      if (d2 > r2) continue;
      const float hh = std::sqrt(r2 - d2);
      if (s.depth + hh <= clip) continue;
      if (visit(static_cast<std::size_t>(j) * w + i, std::max(clip, s.depth - hh))) return;
    }
  }
}

struct Placed {
  ScreenSphere sphere;
  std::uint32_t index;  // in the scene
};

// A copy of the spheres, nearest first by the nearest depth any of their pixels can have (a
// counting sort on that depth: the order only makes pass 1 skip more, any order is right).
// A copy, not an index: pass 1 reads every sphere in this order, and 700,000 reads scattered
// over the scene cost more than the whole pass otherwise.
std::vector<Placed> near_first(const std::vector<ScreenSphere>& sp, float clip, float lo, float hi) {
  const std::size_t buckets = std::clamp<std::size_t>(sp.size() / 8, 1, 1 << 16);
  const float scale = hi > lo ? float(buckets) / (hi - lo) : 0.0f;
  // a sphere wholly in front of the clip plane (the mid view cuts the heap there) has no
  // pixel: left out, with a margin for the rounding of its pixels' depths; half the heap's
  // spheres in a mid view, whose pixels pass 1 visited for nothing
  auto in_front = [clip](const ScreenSphere& s) { return s.depth + s.r * (1 + 1e-5f) < clip; };
  auto bucket = [&](const ScreenSphere& s) {
    const float v = (std::max(clip, s.depth - s.r) - lo) * scale;
    return std::min(buckets - 1, static_cast<std::size_t>(std::max(0.0f, v)));
  };
  std::vector<std::uint32_t> start(buckets + 1, 0);
  for (const auto& s : sp)
    if (!in_front(s)) ++start[bucket(s) + 1];
  for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  std::vector<Placed> out(start[buckets]);
  for (std::size_t k = 0; k < sp.size(); ++k)
    if (!in_front(sp[k])) out[start[bucket(sp[k])]++] = {sp[k], static_cast<std::uint32_t>(k)};
  return out;
}

}  // namespace

CullStats cull_hidden(ScreenScene& scene, int threads) {
  if (threads <= 0) threads = omp_get_max_threads();
  CullStats st;
  auto& sp = scene.spheres;
  st.before = sp.size();
  if (sp.empty()) return st;
  const int w = scene.width, h = scene.height;
  const float clip = scene.clip;
  // a sphere within eps of the nearest surface at a pixel centre is kept (the GL depth test
  // resolves 2^-24 of the range; CPU and GPU square roots differ by far less than eps)
  const float eps = 1e-5f * (scene.far - scene.near);
  const std::vector<Placed> order = near_first(sp, clip, scene.near, scene.far);
  // Pass 1: a CPU depth buffer of pixel centres, filled nearest sphere first; each thread
  // owns a band of rows. A sphere whose nearest possible depth lies beyond the farthest
  // depth already drawn in every tile it touches (by more than eps) can neither lower the
  // buffer nor be kept, so it is skipped without visiting its pixels: behind the first
  // layers that is nearly every sphere of a deep heap.
  // each thread clears its own band below (first touches of 15 MB, shared out)
  const std::unique_ptr<float[]> zbuf(new float[static_cast<std::size_t>(w) * h]);
  std::vector<unsigned char> candidate(sp.size(), 0);
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  std::vector<std::vector<std::uint32_t>> drawn;
  // sphere rows per tile row, so that each thread's band of whole tile rows (no tile shared)
  // holds as many spheres as the others': a heap fills the bottom of its picture
  std::vector<std::size_t> below(tiles_y + 1, 0);
  for (const auto& s : sp) ++below[std::clamp(floor_int(s.y / kTile), 0, tiles_y - 1) + 1];
  for (int k = 0; k < tiles_y; ++k) below[k + 1] += below[k];
  auto band_start = [&](int t, int bands) {  // first row of band t
    if (t >= bands) return h;
    const std::size_t share = sp.size() * std::size_t(t) / std::size_t(bands);
    const int k = int(std::lower_bound(below.begin(), below.end(), share) - below.begin());
    return std::min(h, std::max(0, k) * kTile);
  };
#pragma omp parallel num_threads(threads)
  {
    const int team = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
    drawn.resize(team);
    const int row_lo = t == 0 ? 0 : band_start(t, team), row_hi = band_start(t + 1, team);
    std::fill(zbuf.get() + std::size_t(row_lo) * w, zbuf.get() + std::size_t(row_hi) * w, std::numeric_limits<float>::infinity());
    const int band_tiles_y = (row_hi - row_lo + kTile - 1) / kTile;
    std::vector<float> tile_far(static_cast<std::size_t>(tiles_x) * band_tiles_y, std::numeric_limits<float>::infinity());
    std::vector<unsigned char> stale(tile_far.size(), 0);
    auto farthest = [&](int tx, int ty) {  // ty relative to the band
      const std::size_t k = static_cast<std::size_t>(ty) * tiles_x + tx;
      if (stale[k]) {
        float m = -std::numeric_limits<float>::infinity();
        const int y1 = std::min(row_hi, row_lo + (ty + 1) * kTile), x1 = std::min(w, (tx + 1) * kTile);
        for (int y = row_lo + ty * kTile; y < y1; ++y)
          for (int x = tx * kTile; x < x1; ++x) m = std::max(m, zbuf[static_cast<std::size_t>(y) * w + x]);
        tile_far[k] = m;
        stale[k] = 0;
      }
      return tile_far[k];
    };
    if (row_lo < row_hi)
      for (const Placed& placed : order) {
        const ScreenSphere& s = placed.sphere;
        const int y0 = std::max(row_lo, ceil_int((s.y - s.r - 0.5f)));
        const int y1 = std::min(row_hi - 1, floor_int((s.y + s.r - 0.5f)));
        const int x0 = std::max(0, ceil_int((s.x - s.r - 0.5f)));
        const int x1 = std::min(w - 1, floor_int((s.x + s.r - 0.5f)));
        if (y0 > y1 || x0 > x1) continue;
        const float nearest = std::max(clip, s.depth - s.r) - eps;
        bool hidden = true;
        for (int ty = (y0 - row_lo) / kTile; hidden && ty <= (y1 - row_lo) / kTile; ++ty)
          for (int tx = x0 / kTile; hidden && tx <= x1 / kTile; ++tx) hidden = nearest > farthest(tx, ty);
        if (hidden) continue;
        bool lowered = false, near = false;  // near: within eps of the buffer somewhere, a candidate for pass 2
        for_pixels(s, w, row_lo, row_hi, clip, [&](std::size_t px, float z) {
          near = near || z <= zbuf[px] + eps;
          if (z < zbuf[px]) zbuf[px] = z, lowered = true;
          return false;
        });
        if (!near) continue;
        if (lowered)
          for (int ty = (y0 - row_lo) / kTile; ty <= (y1 - row_lo) / kTile; ++ty)
            for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx) stale[static_cast<std::size_t>(ty) * tiles_x + tx] = 1;
        drawn[t].push_back(placed.index);
      }
  }
  for (const auto& d : drawn)
    for (const std::uint32_t k : d) candidate[k] = 1;
  // Pass 2: keep the candidates that are nearest (within eps) at one pixel centre at least.
  std::vector<unsigned char> keep(sp.size(), 0);
#pragma omp parallel for schedule(dynamic, 4096) num_threads(threads)
  for (std::size_t k = 0; k < sp.size(); ++k)
    if (candidate[k]) for_pixels(sp[k], w, 0, h, clip, [&](std::size_t px, float z) { return keep[k] = z <= zbuf[px] + eps; });
  std::size_t n = 0;
  for (std::size_t k = 0; k < sp.size(); ++k)
    if (keep[k]) sp[n++] = sp[k];
  sp.resize(n);
  st.kept = n;
  return st;
}

}  // namespace render
