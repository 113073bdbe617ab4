// Renderers turn a SceneFrame into pixels. OsmesaRenderer draws with Mesa's off-screen
// llvmpipe (no display); NullRenderer produces the right-sized background image without
// GL, for tests and tools that need the frame's geometry but no pixels.
#pragma once
#include <memory>

#include <opencv2/core.hpp>

#include "render/scene_frame.hpp"
#include "render/screen.hpp"

namespace render {

// analysis: flat, exact species colours, no antialiasing (every pixel is one species or the
// background). photo: shaded spheres (the post-processing in photo_style.hpp adds the rest).
enum class Style { Analysis, Photo };
Style parse_style(const std::string& text);  // "analysis" | "photo"; InputError("--style") otherwise

struct DrawOptions {
  Style style = Style::Analysis;
  bool cull = true;  // CPU pre-pass; changes no pixel (see cull_hidden)
};

struct DrawStats {
  CullStats cull;
  double project_s = 0, cull_s = 0, draw_s = 0, readback_s = 0;
  double context_wait_s = 0;  // after the cull, still waiting for the GL context to be made
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // BGR image of frame.camera's size, row 0 at the top (z_max).
  virtual cv::Mat3b draw(const SceneFrame& frame, const DrawOptions& options, DrawStats* stats = nullptr) = 0;
};

class NullRenderer final : public Renderer {
 public:
  cv::Mat3b draw(const SceneFrame& frame, const DrawOptions& options, DrawStats* stats = nullptr) override;
  int frames = 0;
};

// One OSMesa GL 4.5 core context for the object's lifetime. Spheres are instanced triangles
// ray-cast in the fragment shader with exact depth (gl_FragDepth), so intersecting spheres
// cut each other where they really intersect. The context lives on a thread of the
// renderer's own, so making it, compiling and warming up the shaders (0.11-0.15 s) overlaps the
// caller's work; a failure to make it (core::RunError) surfaces at the first draw().
// draw() is not re-entrant: one caller at a time. Destroy it before main returns (not as
// a static): Mesa tears llvmpipe down in its own exit handlers.
class OsmesaRenderer final : public Renderer {
 public:
  OsmesaRenderer();
  ~OsmesaRenderer() override;
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;
  cv::Mat3b draw(const SceneFrame& frame, const DrawOptions& options, DrawStats* stats = nullptr) override;
  std::string gl_renderer() const;  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  void init();
  static void clear_on_gl_thread(Impl& g, int w, int h, const Rgb& background);
  // draws into the buffers clear_on_gl_thread made ready, which must come first
  void draw_on_gl_thread(const SceneFrame& frame, const ScreenScene& scene, Style style);
};

}  // namespace render
