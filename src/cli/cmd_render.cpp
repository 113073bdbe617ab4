// `segheap render SNAPSHOT`: a simulated heap's front, mid or back view in species colours,
// with the sidecar `segheap analyse` reads.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "render/render_file.hpp"
#include "snapshot/snapshot.hpp"
#include "synth/render_truth.hpp"

namespace cli {

namespace {
struct RenderArgs {
  std::string snapshot, view = "front", style = "analysis", out;
  double px_per_mm = 10;
  bool no_cull = false, quiet = false, grey = false, jpeg_full_colour = false;
  int jpeg_quality = 92;
  std::string transparent;
  double perspective = 0, noise = 4.0, light_gradient = 0.25, bloom = 0, glare = 0, truth_bin_mm = 10, min_coverage = 0.9;
  unsigned long seed = 1;
};
}  // namespace

Action add_render(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Draw a snapshot's heap through the front wall, at the mid-plane or from behind");
  cmd->add_option("SNAPSHOT", a->snapshot, "segheap snapshot (.snap)")->required();
  cmd->add_option("--view", a->view, "front | mid (cut at half the depth) | back")->capture_default_str();
  cmd->add_option("--px-per-mm", a->px_per_mm, "image scale")->capture_default_str();
  cmd->add_option("--style", a->style,
                  "analysis (flat exact species colours, sidecar for analyse) | photo (shaded, uneven light, noise; "
                  "writes IMAGE.truth.json with the true per-bin fractions)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "image file, .png or .jpg (default: SNAPSHOT-VIEW.png beside the snapshot)");
  cmd->add_flag("--no-cull", a->no_cull, "draw every sphere (the hidden-sphere pre-pass changes no pixel; for checks)");
  cmd->add_option("--perspective", a->perspective, "photo style: corner displacement, fraction of the size (0 = none)");
  cmd->add_option("--noise", a->noise, "photo style: sensor noise sigma, 8-bit units")->capture_default_str();
  cmd->add_option("--light-gradient", a->light_gradient, "photo style: right edge this much darker")->capture_default_str();
  cmd->add_option("--bloom", a->bloom, "photo style: bright particles spill this share of their light over their neighbours")
      ->capture_default_str();
  cmd->add_option("--glare", a->glare, "photo style: a reflection of the lamp across the wall, this share of the way to white")
      ->capture_default_str();
  cmd->add_flag("--grey", a->grey, "photo style: a monochrome camera (grey levels)");
  cmd->add_option("--transparent", a->transparent,
                  "NAME=OPACITY: photo style: species NAME lets (1 - OPACITY) of the bed behind it show through");
  cmd->add_option("--seed", a->seed, "photo style: noise seed")->capture_default_str();
  cmd->add_option("--truth-bin-mm", a->truth_bin_mm, "photo style: bin size of the truth file")->capture_default_str();
  cmd->add_option("--jpeg-quality", a->jpeg_quality, "JPEG quality, 1-100 (for .jpg)")->capture_default_str();
  cmd->add_flag("--jpeg-full-colour", a->jpeg_full_colour,
                "JPEG colour at every pixel (4:4:4; default 4:2:0, at half resolution across and down, as cameras write)");
  cmd->add_flag("--quiet", a->quiet, "print only errors");
  return [a] {
    render::RenderRequest req;
    req.frame.view = render::parse_view(a->view);
    req.frame.px_per_mm = a->px_per_mm;
    req.draw.style = render::parse_style(a->style);
    req.draw.cull = !a->no_cull;
    req.photo.perspective = a->perspective;
    req.photo.noise_sigma = a->noise;
    req.photo.light_gradient = a->light_gradient;
    req.photo.seed = a->seed;
    req.photo.bloom = a->bloom;
    req.photo.glare = a->glare;
    req.photo.grey = a->grey;
    if (!a->transparent.empty()) {
      const auto eq = a->transparent.find('=');
      double opacity = -1;  // (not a number, or no NAME=: refused below with the form expected)
      if (eq != std::string::npos && eq > 0) try {
          opacity = core::parse_double(a->transparent.substr(eq + 1), "--transparent");
        } catch (const core::InputError&) {
        }
      if (!(opacity >= 0 && opacity <= 1))
        throw core::InputError("--transparent", "expected NAME=OPACITY with OPACITY in [0, 1], got '" + a->transparent + "'");
      req.photo.transparent = a->transparent.substr(0, eq);
      req.photo.opacity = opacity;
    }
    if (!(a->jpeg_quality >= 1 && a->jpeg_quality <= 100)) throw core::InputError("--jpeg-quality", "must be in [1, 100]");
    req.jpeg_quality = a->jpeg_quality;
    req.jpeg_full_colour = a->jpeg_full_colour;
    if (!(a->bloom >= 0 && a->bloom <= 4)) throw core::InputError("--bloom", "must be in [0, 4]");
    if (!(a->glare >= 0 && a->glare <= 1)) throw core::InputError("--glare", "must be in [0, 1]");
    if (!(a->perspective >= 0 && a->perspective < 0.2)) throw core::InputError("--perspective", "must be in [0, 0.2)");
    if (!(a->noise >= 0)) throw core::InputError("--noise", "must be >= 0");
    if (!(a->light_gradient >= 0 && a->light_gradient < 1)) throw core::InputError("--light-gradient", "must be in [0, 1)");
    std::filesystem::path out = a->out;
    if (out.empty()) {
      out = a->snapshot;
      out.replace_filename(out.stem().string() + "-" + a->view + ".png");
    }
    req.source = a->snapshot;
    render::check_image_extension(out);  // a bad extension is refused before any work
    render::OsmesaRenderer renderer;  // makes its GL context while the snapshot is read
    const auto t0 = std::chrono::steady_clock::now();
    const auto snap = snapshot::read_snapshot(a->snapshot);
    const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto r = render::render_image(snap, req, renderer);
    std::filesystem::path truth;
    std::vector<std::pair<std::filesystem::path, std::string>> extra;
    if (req.draw.style == render::Style::Photo) {
      truth = out.filename().replace_extension(".truth.json");
      extra.emplace_back(truth, synth::render_truth_json(req, r, renderer, a->truth_bin_mm, a->min_coverage));
      truth = out.parent_path() / truth;
    }
    render::save_render(r, req, out, extra);
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!a->quiet) {
      const auto& s = r.stats;
      std::printf("%s: %s view, %d x %d px at %g px/mm, %zu of %zu spheres drawn after culling\n", out.c_str(), a->view.c_str(),
                  r.pixels.cols, r.pixels.rows, a->px_per_mm, s.cull.kept, s.cull.before);
      std::printf("time: read %.3f s, frame %.3f s, project %.3f s, cull %.3f s, waiting for GL %.3f s, draw %.3f s, read-back %.3f s, encode %.3f s; "
                  "%.3f s from the read to the files written\n",
                  read_s, r.frame_s, s.project_s, s.cull_s, s.context_wait_s, s.draw_s, s.readback_s, r.encode_s, total_s);
      if (!r.sidecar.empty()) std::printf("sidecar: %s (segheap analyse %s reads it)\n", r.sidecar.c_str(), out.c_str());
      if (!truth.empty()) std::printf("truth: %s\n", truth.c_str());
    }
    return 0;
  };
}

}  // namespace cli
