// One render written to disk: the image (PNG, or JPEG by extension) and, for the analysis
// style, its sidecar IMAGE.json. Both are written atomically. Used by `segheap render` and
// the demo.
#pragma once
#include <filesystem>
#include <string>

#include "render/photo_style.hpp"
#include "render/renderer.hpp"

namespace render {

struct RenderRequest {
  FrameOptions frame;
  DrawOptions draw;
  PhotoOptions photo;
  int jpeg_quality = 92;
  bool jpeg_full_colour = false;  // 4:4:4 (default: 4:2:0, as cameras write)
  std::string source;  // what to name as the source in the sidecar
};

struct RenderedFile {
  std::filesystem::path image, sidecar;  // sidecar empty for the photo style
  SceneFrame frame;
  DrawStats stats;
  double frame_s = 0;   // the snapshot's bodies placed as spheres (frame_from_snapshot)
  double encode_s = 0;
  std::vector<cv::Point2d> corners;      // box interior BL, BR, TR, TL in the image
  cv::Mat3b pixels;
};

// Refuses (InputError("--out")) an image file name that is not .png, .jpg or .jpeg.
void check_image_extension(const std::filesystem::path& file);
// Encodes by the file's extension (.png, .jpg, .jpeg); InputError("--out") for any other.
std::string encode_image(const cv::Mat3b& image, const std::filesystem::path& file, int jpeg_quality = 92, bool jpeg_full_colour = false);

// Draws (and, for the photo style, adds the camera faults); writes nothing.
RenderedFile render_image(const snapshot::Snapshot& snap, const RenderRequest& request, Renderer& renderer);
// Writes the image as `out` (and its sidecar for the analysis style) plus any `extra`
// files (name beside `out`, content); every file atomically, the image last.
void save_render(RenderedFile& r, const RenderRequest& request, const std::filesystem::path& out,
                 const std::vector<std::pair<std::filesystem::path, std::string>>& extra = {});
// Both.
RenderedFile render_to_file(const snapshot::Snapshot& snap, const RenderRequest& request,
                            const std::filesystem::path& out, Renderer& renderer);

}  // namespace render
