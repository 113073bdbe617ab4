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
  double grid_px = 0;  // screen-grid cell side
};

// Removes spheres that cannot win any pixel's depth test, in place. Conservative by
// construction: a sphere is dropped only when every grid cell its square touches is wholly
// covered by another sphere whose surface over that cell is strictly nearer than the dropped
// sphere's nearest point. So culling changes no pixel of the image, except where two
// surfaces are within one depth-buffer step (2^-24 of the depth range) of each other.
// tests/render checks that bound by rendering with and without culling.
CullStats cull_hidden(ScreenScene& scene);

}  // namespace render
