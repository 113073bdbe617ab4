// `segheap sample heap`: photo-like synthetic heap images with their exact ground truth.
#include <iostream>
#include <map>
#include <memory>

#include "cli/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image_encode.hpp"
#include "synth/synthetic_heap.hpp"

namespace cli {
namespace {

struct SampleArgs {
  std::string preset = "uneven-light", out;
  unsigned long seed = 0;
  double px_per_mm = 0;
  int jpeg_quality = 88;
};

// The presets behind sample_images/: each a fault real photos have.
synth::HeapPhotoSpec preset(const std::string& name) {
  synth::HeapPhotoSpec s;
  s.px_per_mm = 10;
  if (name == "uneven-light") {
    s.light_gradient = 0.35, s.noise_sigma = 5, s.seed = 1;
  } else if (name == "perspective") {
    s.perspective = 0.06, s.light_gradient = 0.15, s.noise_sigma = 4, s.strength = 0.3, s.seed = 2;
  } else if (name == "layered") {
    s.segregation = synth::Segregation::Layered, s.strength = 0.4, s.peak_x_frac = 0.42, s.angle_deg = 36;
    s.noise_sigma = 6, s.light_gradient = 0.1, s.seed = 3;
  } else if (name == "clean") {
    s.seed = 5;  // no photo faults at all: the pipeline must give the truth back
  } else if (name == "mixed") {
    s.segregation = synth::Segregation::Mixed, s.noise_sigma = 3, s.seed = 4;
  } else {
    throw core::InputError("--preset", "unknown preset '" + name + "' (uneven-light, perspective, layered, mixed, clean)");
  }
  return s;
}

}  // namespace

Action add_sample(CLI::App& app) {
  auto args = std::make_shared<SampleArgs>();
  auto* cmd = app.add_subcommand("sample", "Make photo-like synthetic heap images with exact ground truth");
  auto* heap = cmd->add_subcommand("heap", "A two-species heap photo (IMAGE) and its truth (IMAGE stem + .truth.json)");
  cmd->require_subcommand(1);
  heap->add_option("--preset", args->preset, "uneven-light, perspective, layered, mixed or clean")->capture_default_str();
  heap->add_option("--out", args->out, "image file to write (.jpg or .png)")->required();
  heap->add_option("--seed", args->seed, "override the preset's seed");
  heap->add_option("--px-per-mm", args->px_per_mm, "override the preset's resolution");
  heap->add_option("--jpeg-quality", args->jpeg_quality, "JPEG quality (for .jpg)")->capture_default_str();
  return [args] {
    auto spec = preset(args->preset);
    if (args->seed) spec.seed = args->seed;
    if (args->px_per_mm > 0) spec.px_per_mm = args->px_per_mm;
    const std::filesystem::path out = args->out;
    const std::string ext = out.extension().string();
    if (ext != ".jpg" && ext != ".jpeg" && ext != ".png") throw core::InputError("--out", "must end in .jpg or .png");
    const auto photo = synth::make_heap_photo(spec);
    const std::string encoded = core::encode_image(photo.image, ext, args->jpeg_quality);
    std::string command = "segheap sample heap --preset " + args->preset + " --out " + out.filename().string();
    if (args->seed) command += " --seed " + std::to_string(args->seed);
    if (args->px_per_mm > 0) command += " --px-per-mm " + std::to_string(args->px_per_mm);
    auto truth_path = out;
    truth_path.replace_extension(".truth.json");
    if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
    core::write_file_atomic(truth_path, synth::truth_json(photo, 10.0, 0.9, command));
    core::write_file_atomic(out, encoded);
    std::cout << "wrote " << out.string() << " (" << photo.image.cols << "x" << photo.image.rows << ") and "
              << truth_path.string() << "\n";
    return 0;
  };
}

}  // namespace cli
