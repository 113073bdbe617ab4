// `segheap analyse IMAGE`: options -> analysis::AnalyseOptions -> report files.
#include <iostream>
#include <memory>

#include "analysis/pipeline.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "report/html_report.hpp"
#include "report/analysis_report.hpp"

namespace cli {
namespace {

struct AnalyseArgs {
  std::string image, profile, roi, corners, box_mm, origin_px, bin_sweep, species_masks, flat_field, draw = "binomial";
  std::string out = "out/analyse";
  double mm_per_px = 0, bin_mm = 10, min_coverage = 0.9, diameter_mm = 0;
  int realisations = 100, auto_species = 2, grid_offsets = 4;
  unsigned long seed = 1;
  bool white_balance = false, no_sidecar = false, deglare = false;
  std::string unmix;  // with --unmix: empty (labels), labels or shares
  std::string mask_foreground = "white";
  std::string grey_threshold;
  std::string transparent;
  std::string jpeg_colour;
  std::string glare_reference;
};

analysis::AnalyseOptions to_options(const AnalyseArgs& a, const CLI::App& cmd) {
  analysis::AnalyseOptions o;
  o.image = a.image;
  if (!a.species_masks.empty()) {
    for (const auto& item : core::split(a.species_masks, ',')) {
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
        throw core::InputError("--species-masks", "expected NAME=FILE,NAME=FILE, got '" + item + "'");
      o.species_masks.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    }
  } else if (a.image.empty()) {
    throw core::InputError("IMAGE", "give an image to analyse (or --species-masks)");
  }
  auto& c = o.calibration;
  if (cmd.count("--mm-per-px")) c.mm_per_px = a.mm_per_px;
  if (!a.origin_px.empty()) {
    const auto v = core::parse_doubles(a.origin_px, "--origin-px", 2);
    c.origin_px = cv::Point2d(v[0], v[1]);
  }
  if (a.corners == "auto") {
    c.auto_corners = true;
  } else if (!a.corners.empty()) {
    std::vector<cv::Point2d> pts;
    for (const auto& p : core::parse_points(a.corners, "--corners")) pts.emplace_back(p[0], p[1]);
    c.corners = pts;
  }
  if (!a.box_mm.empty()) {
    const auto v = core::parse_doubles(a.box_mm, "--box-mm", 2);
    c.box_mm = cv::Size2d(v[0], v[1]);
  }
  if (!a.roi.empty()) c.roi = analysis::parse_roi(a.roi);
  o.mask_foreground_white = a.mask_foreground == "white";
  o.use_sidecar = !a.no_sidecar;
  o.profile = a.profile;
  o.auto_species = a.auto_species;
  if (cmd.count("--diameter-mm")) o.diameter_mm = a.diameter_mm;
  o.white_balance = a.white_balance;
  if (cmd.count("--unmix")) o.unmix = a.unmix.empty() ? analysis::UnmixMode::Labels : analysis::unmix_mode_from(a.unmix, "--unmix");
  if (!a.transparent.empty()) o.transparent = analysis::TransparentOption::parse(a.transparent);
  o.deglare = a.deglare;
  o.glare_reference = a.glare_reference;
  if (!a.jpeg_colour.empty())
    o.jpeg_colour = a.jpeg_colour == "guided" ? analysis::JpegColourUpsampling::guided : analysis::JpegColourUpsampling::libjpeg;
  if (cmd.count("--grey-threshold")) o.grey_threshold = analysis::GreyThreshold::parse(a.grey_threshold);
  if (a.flat_field == "auto") o.flat_field = analysis::FlatField::Auto;
  else if (!a.flat_field.empty()) o.flat_field = analysis::FlatField::Reference, o.flat_field_image = a.flat_field;
  o.bin_mm = a.bin_mm;
  o.min_coverage = a.min_coverage;
  if (!a.bin_sweep.empty()) o.bin_sweep_mm = core::parse_doubles(a.bin_sweep, "--bin-sweep");
  o.grid_offset_steps = a.grid_offsets;
  o.baseline.realisations = a.realisations;
  o.baseline.seed = a.seed;
  if (a.draw == "normal") o.baseline.draw = analysis::BaselineDraw::Normal;
  return o;
}

}  // namespace

Action add_analyse(CLI::App& app) {
  auto args = std::make_shared<AnalyseArgs>();
  auto* cmd = app.add_subcommand("analyse", "Analyse a heap photo or render: CoV per species, baseline, maps");
  cmd->footer(
      "Calibration: --mm-per-px for a fronto-parallel image (bins anchored at --origin-px, default the image's\n"
      "bottom-left), or --corners with --box-mm to rectify a photo taken at an angle, or nothing for a render\n"
      "whose sidecar IMAGE.json lies beside it. Example:\n"
      "  segheap analyse heap.jpg --corners \"102,1530;1480,1522;1490,130;95,140\" --box-mm 191,200 --out out/heap");
  cmd->add_option("IMAGE", args->image, "photo or render (PNG, JPEG or TIFF)");
  cmd->add_option("--out", args->out, "output folder (result.json, bins.csv, overlay.png, map_*.png)")->capture_default_str();
  cmd->add_option("--profile", args->profile,
                  "colour profile TOML, or 'auto' to cluster the colours (default: the sidecar's, else assets/profiles/bp-taed.toml)");
  cmd->add_option("--auto-species", args->auto_species, "species to find with --profile auto")->capture_default_str();
  cmd->add_option("--diameter-mm", args->diameter_mm, "particle diameter for every species (overrides the profile)");
  cmd->add_option("--mm-per-px", args->mm_per_px, "scale of a fronto-parallel image");
  cmd->add_option("--origin-px", args->origin_px, "X,Y: pixel of the box's bottom-left interior corner (with --mm-per-px)");
  cmd->add_option("--corners", args->corners, "\"x,y;x,y;x,y;x,y\": box interior corners, bottom-left; bottom-right; top-right; top-left; or auto: "
                  "found in the photo (printed, drawn in corners.png, refused when not found with confidence)");
  cmd->add_option("--box-mm", args->box_mm, "W,H: box interior width and height in mm");
  cmd->add_option("--roi", args->roi, "circle:CX,CY,R or polygon:\"x,y;x,y;...\" in input pixels (default: the box interior)");
  cmd->add_flag("--no-sidecar", args->no_sidecar, "ignore IMAGE.json beside the image");
  cmd->add_option("--unmix", args->unmix,
                  "two species: split the heap's pixels by the shares of their colour: labels (the default) gives each "
                  "pixel the species with the larger share (puts back the rims lost where the species touch); shares "
                  "counts each particle pixel's shares to both in every bin (keeps each species' area through blur and "
                  "JPEG)")
      ->expected(0, 1)
      ->check(CLI::IsMember({"labels", "shares"}));
  cmd->add_option("--transparent", args->transparent,
                  "NAME or NAME=SHARE: two species, NAME see-through: a pixel showing at least SHARE of NAME's colour "
                  "(default: the valley of the heap's shares, found in the photo) is NAME (unmixes as --unmix labels "
                  "unless --unmix shares is given)");
  cmd->add_option("--jpeg-colour", args->jpeg_colour,
                  "a JPEG whose colour is kept at half resolution (4:2:0, as cameras write): guided brings it to every "
                  "pixel weighted by the likeness of the pixels' brightness (a colour edge stays sharp where it shows in "
                  "brightness; slower), libjpeg by libjpeg's fixed weights (default: guided with --transparent, else libjpeg)")
      ->check(CLI::IsMember({"guided", "libjpeg"}));
  cmd->add_flag("--deglare", args->deglare,
                "remove a reflection on the wall as a white veil, read from the darkest pixels within 3 particle diameters");
  cmd->add_option("--glare-reference", args->glare_reference,
                  "FILE: a photo of the empty box under the same lamp, taken like the image: the veil is read from it "
                  "(implies --deglare; also for species that differ in brightness only)");
  cmd->add_option("--grey-threshold", args->grey_threshold,
                  "two species that differ in brightness only (a grey camera): the grey level that splits them: auto "
                  "(the photo's own minimum-error threshold, the default for such a profile), profile (the profile's "
                  "nearest level) or N (0-254, the light species above it)");
  cmd->add_flag("--white-balance", args->white_balance, "grey-world white balance over the region of interest");
  cmd->add_option("--flat-field", args->flat_field, "FILE (empty box under the same light) or 'auto' (from the image itself)");
  cmd->add_option("--bin-mm", args->bin_mm, "square bin side in mm")->capture_default_str();
  cmd->add_option("--min-coverage", args->min_coverage, "a bin counts where the heap covers at least this share")->capture_default_str();
  cmd->add_option("--bin-sweep", args->bin_sweep, "comma-separated bin sizes in mm for sweep.csv, e.g. 5,10,15,20");
  cmd->add_option("--grid-offsets", args->grid_offsets,
                  "N: also the CoV on N x N grids shifted by bin/N (mean and range in result.json; 0: not)")
      ->capture_default_str();
  cmd->add_option("--realisations", args->realisations, "random-mixture realisations")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the random-mixture draws (and of --profile auto)")->capture_default_str();
  cmd->add_option("--baseline-draw", args->draw, "binomial or normal (the paper's choice)")
      ->check(CLI::IsMember({"binomial", "normal"}))
      ->capture_default_str();
  cmd->add_option("--species-masks", args->species_masks, "NAME=FILE,NAME=FILE: pre-segmented binary masks instead of colours");
  cmd->add_option("--mask-foreground", args->mask_foreground, "white or black: which pixels of a species mask are the species")
      ->check(CLI::IsMember({"white", "black"}))
      ->capture_default_str();
  return [args, cmd] {
    const auto options = to_options(*args, *cmd);
    const auto result = analysis::analyse(options);
    const auto files = report::write_analysis(result, args->out);
    std::cout << report::summary_text(result);
    std::cout << "  results      " << args->out << "/ (";
    for (std::size_t i = 0; i < files.size(); ++i) std::cout << (i ? ", " : "") << files[i].filename().string();
    std::cout << ")\n";
    std::cout << "  report       " << report::write_folder_report(args->out).string() << "\n";
    return 0;
  };
}

}  // namespace cli
