// Spheres in screen space, and the CPU pre-pass that drops the ones no pixel can show.
#pragma once
#include <cstdint>
#include <vector>

#include "render/scene_frame.hpp"

namespace render {

// A sphere as the rasteriser sees it: pixels, GL convention (x right, y up from the
// bottom edge, pixel centres at +0.5), depth in pixels along the view direction.
struct ScreenSphere {
  float x, y, depth, r;
  std::uint32_t species;
};

struct ScreenScene {
  std::vector<ScreenSphere> spheres;
  int width = 0, height = 0;
  float clip = -1e30f;   // depth before which nothing is drawn (mid view's cut)
  float near = 0, far = 1;  // depth range of everything drawn
};

ScreenScene project(const SceneFrame& frame);

struct CullStats {
  std::size_t before = 0, kept = 0;
};

// Removes spheres that cannot win any pixel's depth test, in place: a CPU depth buffer of
// the pixel centres (the only points the rasteriser samples — there is no antialiasing)
// keeps each sphere that is nearest, within eps = 1e-5 of the depth range, at one pixel
// centre at least. So culling changes no pixel of the image: a dropped sphere loses every
// pixel it covers by more than eps, i.e. by ~170 steps of the 24-bit depth buffer.
// tests/render checks that bound by rendering with and without culling. threads: how many
// (0: OpenMP's count); the spheres kept are the same for any.
CullStats cull_hidden(ScreenScene& scene, int threads = 0);

}  // namespace render
