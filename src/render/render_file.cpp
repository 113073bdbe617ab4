#include "render/render_file.hpp"

#include <algorithm>
#include <chrono>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image_encode.hpp"
#include "render/sidecar.hpp"

namespace render {

namespace {
std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}
}  // namespace

void check_image_extension(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    throw core::InputError("--out", "'" + file.string() + "': images are written as .png or .jpg");
}

std::string encode_image(const cv::Mat3b& image, const std::filesystem::path& file, int jpeg_quality, bool jpeg_full_colour) {
  check_image_extension(file);
  const std::string ext = lower_extension(file);
  return core::encode_image(image, ext, jpeg_quality, jpeg_full_colour);
}

RenderedFile render_image(const snapshot::Snapshot& snap, const RenderRequest& req, Renderer& renderer) {
  RenderedFile r;
  const auto t0 = std::chrono::steady_clock::now();
  r.frame = frame_from_snapshot(snap, req.frame, req.source);
  r.frame_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.pixels = renderer.draw(r.frame, req.draw, &r.stats);
  const auto o = r.frame.camera.origin_px();
  const cv::Rect2d box(o[0], 0, r.frame.camera.width(), o[1]);
  r.corners = box_corners(box);
  if (req.draw.style == Style::Photo) {
    // a transparent species: where it shows, from the flat render of the same frame
    cv::Mat1b see_through;
    double particle_px = 10;
    if (!req.photo.transparent.empty()) {
      const auto it = std::find_if(r.frame.species.begin(), r.frame.species.end(),
                                   [&](const Species& s) { return s.name == req.photo.transparent; });
      if (it == r.frame.species.end()) {
        std::string names;
        for (const auto& s : r.frame.species) names += (names.empty() ? "" : ", ") + s.name;
        throw core::InputError("--transparent", "no species '" + req.photo.transparent + "' in the snapshot (it has " + names + ")");
      }
      DrawOptions flat = req.draw;
      flat.style = Style::Analysis;
      const cv::Mat3b labels = renderer.draw(r.frame, flat, nullptr);
      const cv::Vec3b c(it->colour[2], it->colour[1], it->colour[0]);
      cv::inRange(labels, c, c, see_through);
      if (it->diameter_mm > 0) particle_px = it->diameter_mm * r.frame.camera.px_per_mm;
    }
    Photo p = make_photo(r.pixels, box, r.frame.background, req.photo, see_through, particle_px);
    r.pixels = p.image;
    r.corners = p.corners;
  }
  return r;
}

void save_render(RenderedFile& r, const RenderRequest& req, const std::filesystem::path& out,
                 const std::vector<std::pair<std::filesystem::path, std::string>>& extra) {
  r.image = out;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string bytes = encode_image(r.pixels, out, req.jpeg_quality, req.jpeg_full_colour);
  r.encode_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  // every name first: a folder in place of one of them would leave the others written
  std::vector<std::filesystem::path> names{out};
  if (req.draw.style == Style::Analysis) names.push_back(std::filesystem::path(out).replace_extension(".json"));
  for (const auto& e : extra) names.push_back(out.parent_path() / e.first);
  for (const auto& n : names)
    if (std::filesystem::is_directory(n)) throw core::InputError(n.string(), "is a folder: render writes a file of that name");
  if (req.draw.style == Style::Analysis) {
    r.sidecar = std::filesystem::path(out).replace_extension(".json");
    core::write_file_atomic(r.sidecar, sidecar_json(r.frame, "analysis", req.source));
  }
  for (const auto& [name, content] : extra) core::write_file_atomic(out.parent_path() / name, content);
  core::write_file_atomic(out, bytes);
}

RenderedFile render_to_file(const snapshot::Snapshot& snap, const RenderRequest& req, const std::filesystem::path& out,
                            Renderer& renderer) {
  check_image_extension(out);  // before any work
  RenderedFile r = render_image(snap, req, renderer);
  save_render(r, req, out);
  return r;
}

}  // namespace render
