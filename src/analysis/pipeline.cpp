#include "analysis/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "analysis/auto_profile.hpp"
#include "analysis/heap_mask.hpp"
#include "analysis/image_io.hpp"
#include "analysis/jpeg_colour.hpp"
#include "analysis/labels.hpp"
#include "analysis/lighting.hpp"
#include "core/assets.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace analysis {
namespace {

// Builds a label image from one binary mask per species (pixels > 127 belong to it, or
// pixels <= 127 when the masks mark their objects in black). Where masks overlap the first wins.
cv::Mat1b labels_from_masks(const AnalyseOptions& o, ColourProfile& profile) {
  cv::Mat1b labels;
  profile = ColourProfile{};
  profile.name = "species masks";
  for (std::size_t i = 0; i < o.species_masks.size(); ++i) {
    const auto& [name, file] = o.species_masks[i];
    const cv::Mat1b m = load_grey_image(file);
    if (labels.empty()) labels = cv::Mat1b(m.size(), kBackground);
    if (m.size() != labels.size())
      throw core::InputError(file.string(), "mask size differs from the first mask's");
    for (int y = 0; y < m.rows; ++y) {
      const auto* mp = m.ptr<std::uint8_t>(y);
      auto* lp = labels.ptr<std::uint8_t>(y);
      for (int x = 0; x < m.cols; ++x)
        if ((mp[x] > 127) == o.mask_foreground_white && lp[x] == kBackground) lp[x] = static_cast<std::uint8_t>(i);
    }
    SpeciesColours s;
    s.name = name;
    // a nominal colour per species for the overlay only
    static const Rgb palette[] = {{230, 215, 180}, {40, 90, 190}, {60, 160, 80}, {200, 60, 50}};
    s.colours.push_back(palette[i % 4]);
    profile.species.push_back(s);
  }
  profile.validate("--species-masks");
  return labels;
}

ColourProfile choose_profile(const AnalyseOptions& o, const Calibrated& c, const Sidecar* sidecar,
                             std::string& source) {
  if (o.profile == "auto") {
    AutoProfileOptions ao;
    ao.species = o.auto_species;
    ao.seed = o.baseline.seed;
    ao.diameter_mm = o.diameter_mm.value_or(0.0);
    source = "auto (k-means in CIELAB, seed " + std::to_string(ao.seed) + ")";
    return auto_profile(c.image, c.roi, ao);
  }
  if (!o.profile.empty()) {
    source = o.profile;
    return ColourProfile::load(o.profile);
  }
  if (sidecar) {
    source = "sidecar";
    return sidecar->profile;
  }
  const auto file = core::asset("profiles/bp-taed.toml");
  source = file.string();
  return ColourProfile::load(file);
}

// Particles per used bin: the covered area over the mixture's mean projected particle
// area, N_k = A_k Σ_i P_i / a_i with a_i = π d_i² / 4 and P_i the overall area fractions.
std::vector<double> particles_per_bin(const BinSizeResult& b, const ColourProfile& profile, double mm_per_px) {
  double per_mm2 = 0;
  for (std::size_t i = 0; i < profile.species.size(); ++i) {
    const double d = profile.species[i].diameter_mm;
    if (!(d > 0)) return {};
    per_mm2 += b.stats.species[i].fraction / (M_PI * d * d / 4.0);
  }
  std::vector<double> n;
  for (std::size_t k : b.stats.used) n.push_back(double(b.counts[k].heap_px) * mm_per_px * mm_per_px * per_mm2);
  return n;
}

void surface_and_repose(AnalysisResult& r) {
  const auto& cal = r.calibration;
  std::vector<double> xs, hs;
  double left = 1e300, right = -1e300;
  // each column's first ROI row and first heap row, found row by row (a column at a time
  // would stride across the whole image) in strips of columns on the team, each strip until
  // its columns' heap tops are all found; the row's update is branch-free (vectorised)
  const int cols = r.heap.cols, strip = 256;
  std::vector<int> first_roi(cols, -1), first_heap(cols, -1);
#pragma omp parallel for schedule(dynamic, 1)
  for (int x0 = 0; x0 < cols; x0 += strip) {
    const int x1 = std::min(cols, x0 + strip);
    for (int y = 0; y < r.heap.rows; y += 8) {
      for (int yy = y; yy < std::min(r.heap.rows, y + 8); ++yy) {
        const auto* roi = r.roi.ptr<std::uint8_t>(yy);
        const auto* heap = r.heap.ptr<std::uint8_t>(yy);
        for (int x = x0; x < x1; ++x) {
          const bool open = first_heap[x] < 0;
          first_roi[x] = open && first_roi[x] < 0 && roi[x] ? yy : first_roi[x];
          first_heap[x] = open && heap[x] ? yy : first_heap[x];
        }
      }
      if (std::all_of(first_heap.begin() + x0, first_heap.begin() + x1, [](int v) { return v >= 0; })) break;
    }
  }
  for (int x = 0; x < cols; ++x) {
    const int top_roi = first_roi[x], top_heap = first_heap[x];
    if (top_roi < 0) continue;
    const double x_mm = (x + 0.5 - cal.origin_px.x) * cal.mm_per_px;
    left = std::min(left, x_mm);
    right = std::max(right, x_mm);
    xs.push_back(x_mm);
    hs.push_back(top_heap < 0 ? std::nan("") : (cal.origin_px.y - top_heap) * cal.mm_per_px);
  }
  if (!xs.empty()) r.repose = angle_of_repose(xs, hs, left, right);
}

// A greyscale image (every pixel's channels equal) has no hue to tell species apart by: with
// a profile whose species differ in colour every pixel would go to the greyest species.
void refuse_grey_image_for_colours(const cv::Mat3b& image, const std::filesystem::path& file, const ColourProfile& profile,
                                   const std::string& profile_source) {
  for (int y = 0; y < image.rows; ++y)
    for (const cv::Vec3b* p = image.ptr<cv::Vec3b>(y), *e = p + image.cols; p < e; ++p)
      if ((*p)[0] != (*p)[1] || (*p)[1] != (*p)[2]) return;  // colour
  for (const auto& s : profile.species)
    for (const Rgb& c : s.colours)
      if (std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}) > 24)
        throw core::InputError(file.string(), "is a greyscale image (no colour), but the profile (" + profile_source +
                                                  ") tells its species apart by colour (" + s.name +
                                                  "): give a colour image, or a profile of grey levels");
}

}  // namespace

namespace {

BinGrid grid_at(const AnalysisResult& r, double bin_mm) {
  if (!(bin_mm > 0)) throw core::InputError("--bin-mm", "must be > 0");
  BinGrid g;
  g.bin_px = bin_mm / r.calibration.mm_per_px;
  g.origin_px = r.calibration.origin_px;
  if (g.bin_px < 2)
    throw core::InputError("--bin-mm", "a " + core::number_text(bin_mm) + " mm bin is under 2 pixels at this scale");
  return g;
}

BinSizeResult bins_from_counts(const AnalysisResult& r, double bin_mm, const BinGrid& grid, std::vector<BinCounts> counts,
                               double min_coverage, const BaselineOptions& bo) {
  BinSizeResult b;
  b.bin_mm = bin_mm;
  b.grid = grid;
  std::vector<std::string> names;
  for (const auto& s : r.profile.species) names.push_back(s.name);
  b.counts = std::move(counts);
  b.stats = bin_statistics(b.counts, names, min_coverage);
  b.particles = particles_per_bin(b, r.profile, r.calibration.mm_per_px);
  if (!b.particles.empty()) {
    std::vector<double> p;
    for (const auto& s : b.stats.species) p.push_back(s.fraction);
    b.baseline = random_mixture_baseline(b.particles, p, names, bo);
  }
  return b;
}

}  // namespace

BinSizeResult bin_at(const AnalysisResult& r, double bin_mm, double min_coverage, const BaselineOptions& bo) {
  const BinGrid grid = grid_at(r, bin_mm);
  return bins_from_counts(r, bin_mm, grid, count_bins(r.labels, r.heap, grid, r.profile.species.size(), r.shares), min_coverage, bo);
}

namespace {

// The mean particle diameter: `override` (--diameter-mm), else the profile's species' mean,
// else 1 mm; it sizes the heap mask's closing and the glare window, not the baseline.
double particle_mm(const ColourProfile& profile, const std::optional<double>& override) {
  if (override && *override > 0) return *override;
  double d_mm = 0;
  int known = 0;
  for (const auto& s : profile.species)
    if (s.diameter_mm > 0) d_mm += s.diameter_mm, ++known;
  return known ? d_mm / known : 1.0;
}

// A photo of the empty box taken like the image (a flat field, a glare reference), brought
// onto the analysed image: the same size as the input, then rectified as it was. Stretching
// another size onto it would correct the wrong pixels.
cv::Mat3b reference_photo(const std::filesystem::path& file, const std::string& what, cv::Size input_size, const Calibrated& c) {
  cv::Mat3b photo = load_colour_image(file);
  if (photo.size() != input_size)
    throw core::InputError(file.string(), "is " + std::to_string(photo.cols) + " x " + std::to_string(photo.rows) + " px, the image " +
                                              std::to_string(input_size.width) + " x " + std::to_string(input_size.height) +
                                              " px: " + what + " must be the same size");
  if (c.calibration.homography) {
    cv::Mat3b warped;
    cv::warpPerspective(photo, warped, cv::Mat(*c.calibration.homography), c.image.size());
    return warped;
  }
  return photo;
}

}  // namespace

AnalysisResult analyse(AnalyseOptions o) {
  AnalysisResult r;
  r.input = o.species_masks.empty() ? o.image.string() : o.species_masks.front().second.string();
  if (o.unmix != UnmixMode::Off && !o.species_masks.empty()) throw core::InputError("--unmix", "needs a photo's colours, not --species-masks");
  if (o.grey_threshold && !o.species_masks.empty())
    throw core::InputError("--grey-threshold", "needs a photo's grey levels, not --species-masks");
  if (!o.glare_reference.empty()) {
    if (!o.species_masks.empty()) throw core::InputError("--glare-reference", "needs a photo, not --species-masks");
    o.deglare = true;
  }
  if (o.deglare && !o.species_masks.empty()) throw core::InputError("--deglare", "needs a photo, not --species-masks");
  std::optional<Sidecar> sidecar;
  cv::Mat3b input;
  cv::Mat1b mask_labels;
  // a photo rectified through its corners is warped band by band behind its decoder
  std::optional<IncomingImage> incoming;
  std::optional<JpegColour> jpeg;  // a JPEG photo's colour sampling and quality, from its header
  auto finish_input = [&] {
    if (!incoming) return;
    double transparent = 0;
    input = incoming->finish(&transparent, &r.warnings);
    incoming.reset();
    if (transparent > 0)
      r.warnings.push_back(core::number_text(100 * transparent) +
                           " % of the image's pixels are fully transparent and were analysed by their colour (exclude them with --roi)");
  };
  if (o.species_masks.empty()) {
    r.jpeg_upsampling = o.jpeg_colour.value_or(o.transparent ? JpegColourUpsampling::guided : JpegColourUpsampling::libjpeg);
    jpeg = read_jpeg_colour(o.image);
    if (jpeg && jpeg->across * jpeg->down > 1) r.jpeg_colour = jpeg;
    incoming.emplace(o.image, r.jpeg_upsampling);
    input = incoming->image();
    if (o.calibration.corners && !o.calibration.auto_corners)
      o.calibration.await_rows = [&incoming](int n) { return incoming->await_rows(n); };
    else
      finish_input();
    if (o.use_sidecar) sidecar = find_sidecar(o.image);
  } else {
    mask_labels = labels_from_masks(o, r.profile);
    input = cv::Mat3b(mask_labels.size(), cv::Vec3b(0, 0, 0));
  }
  r.input_size = input.size();
  if (sidecar) o.calibration.sidecar = &*sidecar;
  if (o.calibration.auto_corners) {
    if (!o.species_masks.empty()) throw core::InputError("--corners", "auto needs a photo, not --species-masks");
    if (!o.calibration.box_mm) throw core::InputError("--box-mm", "needed with --corners auto (box interior width,height in mm)");
    r.found_box = find_box_corners(input);
    o.calibration.corners = r.found_box->corners;
    // the input, at most 1200 px wide, for the picture of the corners found
    const double f = std::min(1.0, 1200.0 / input.cols);
    cv::resize(input, r.input_preview, cv::Size(), f, f, cv::INTER_AREA);
    r.input_preview_scale = f;
  }
  Calibrated c = calibrate(input, o.calibration);
  o.calibration.await_rows = nullptr;
  finish_input();
  if (r.found_box) c.calibration.method = "corners found automatically";
  r.calibration = c.calibration;
  r.roi = c.roi;

  if (o.species_masks.empty()) {
    if (o.flat_field == FlatField::Reference) {
      c.image = flat_field(c.image, reference_photo(o.flat_field_image, "a flat field", input.size(), c));
    } else if (o.flat_field == FlatField::Auto) {
      c.image = flat_field_auto(c.image, c.roi);
    }
    if (o.white_balance) c.image = white_balance_grey_world(c.image, c.roi);
    r.profile = choose_profile(o, c, sidecar ? &*sidecar : nullptr, r.profile_source);
    if (o.deglare) {
      if (o.glare_reference.empty() && differ_in_brightness_only(r.profile))
        throw core::InputError("--deglare", "reads the veil from the darkest channel nearby, which in a photo of species that differ in "
                                            "brightness only (" + r.profile_source + ") is the dark species' shading, not the backing: "
                                            "it would take a veil off the whole heap (photograph the empty box under the same lamp "
                                            "and give it as --glare-reference, or keep glare off the heap, or --roi it out)");
      // the veil is measured against the background's darkest channel
      double floor = r.profile.background.empty() ? 0 : 255;
      for (const Rgb& b : r.profile.background) floor = std::min<double>(floor, *std::min_element(b.begin(), b.end()));
      const double particle_px = particle_mm(r.profile, o.diameter_mm) / c.calibration.mm_per_px;
      GlareVeil veil;
      cv::Mat1f share;
      if (o.glare_reference.empty()) {
        veil.source = "the darkest channel of the darkest pixels within 3 particle diameters";
        share = glare_veil(c.image, 3 * particle_px, floor);
      } else {
        veil.source = "the empty box's photo " + o.glare_reference.string() + " (its darkest channel, smoothed over a particle diameter)";
        share = glare_veil_from_reference(reference_photo(o.glare_reference, "a glare reference", input.size(), c), particle_px, floor);
      }
      double lo = 0, hi = 0;
      cv::minMaxLoc(share, &lo, &hi, nullptr, nullptr, c.roi);
      veil.max_share = hi;
      veil.mean_share = cv::mean(share, c.roi)[0];
      c.image = remove_veil(c.image, share);
      r.glare = veil;
    }
    refuse_grey_image_for_colours(input, o.image, r.profile, r.profile_source);
    if (o.unmix != UnmixMode::Off) check_unmixable(r.profile);
    if (o.grey_threshold && !differ_in_brightness_only(r.profile))
      throw core::InputError("--grey-threshold", "splits two species that differ in brightness only; the profile (" +
                                                     r.profile_source + ") tells its species apart by colour");
    r.labels = ColourClassifier::for_profile(r.profile)->classify(c.image, c.roi);
  } else {
    r.profile_source = "--species-masks";
    r.labels = warp_like(mask_labels, r.calibration, c.image.size());
    r.labels.setTo(kOutsideRoi, c.roi == 0);
  }
  if (o.diameter_mm) {
    if (!(*o.diameter_mm > 0)) throw core::InputError("--diameter-mm", "must be > 0");
    for (auto& s : r.profile.species) s.diameter_mm = *o.diameter_mm;
  }
  r.image = c.image;
  r.label_counts = count_labels(r.labels, r.profile.species.size());

  const double particle_mm = analysis::particle_mm(r.profile, std::nullopt);  // closing radius only
  // an image, a scale or a particle size that leaves nothing to bin is said so, by name
  const std::string scale_from = o.calibration.corners ? "--box-mm" : o.calibration.mm_per_px ? "--mm-per-px" : o.image.string();
  const int side = std::min(r.labels.cols, r.labels.rows);
  const std::string size = std::to_string(r.labels.cols) + " x " + std::to_string(r.labels.rows) + " px";
  if (side < 8) throw core::InputError(o.image.string(), "the analysed image is " + size + ": too small (at least 8 px a side)");
  const double particle_px = particle_mm / r.calibration.mm_per_px;
  if (!(particle_px <= side / 2.0))
    throw core::InputError(o.diameter_mm ? "--diameter-mm" : scale_from,
                           "a particle " + core::number_text(particle_mm) + " mm across is " + core::number_text(particle_px) +
                               " px at this scale, more than half the analysed image (" + size + ")");
  for (double b : o.bin_sweep_mm)
    if (!(b > 0)) throw core::InputError("--bin-sweep", "every bin size must be > 0");
  if (o.grid_offset_steps != 0) check_offset_steps(o.grid_offset_steps);
  r.heap = heap_mask(r.labels, r.roi, particle_px);
  r.heap_px = cv::countNonZero(r.heap);
  if (r.heap_px == 0)
    throw core::InputError(r.input, "no particle pixels found in the region of interest (wrong profile or ROI?)");
  cv::Mat1w* shares = o.unmix == UnmixMode::Shares ? &r.shares : nullptr;
  if (o.transparent) {
    if (!o.species_masks.empty()) throw core::InputError("--transparent", "splits a colour image's pixels, not --species-masks");
    check_transparent(r.profile, *o.transparent);  // before the unmixing, whose refusals name --unmix
  }
  // the split refines the unmixing: --transparent alone unmixes by labels
  if (o.transparent || o.unmix != UnmixMode::Off) r.unmix = unmix_two_species(r.image, r.labels, r.heap, r.profile, shares);
  if (o.transparent) {
    r.transparent = split_transparent(r.image, r.labels, r.heap, r.profile, *o.transparent, shares);
    if (jpeg)
      if (std::string w = see_through_jpeg_warning(o.transparent->species, *jpeg, r.jpeg_upsampling); !w.empty())
        r.warnings.push_back(std::move(w));
  }
  if (o.species_masks.empty() && differ_in_brightness_only(r.profile)) {
    const GreyThreshold how = o.grey_threshold.value_or(GreyThreshold{});
    if (how.mode != GreyThreshold::Mode::Profile) r.grey_split = split_grey_levels(r.image, r.labels, r.heap, r.profile, how);
  }

  // one counting pass for the main bins and the grid offsets: the main grid is the unshifted
  // union of cells of 1/steps of a bin (whole bins when the offsets are off)
  const BinGrid main_grid = grid_at(r, o.bin_mm);
  const FineCells fine = count_fine_cells(r.labels, r.heap, main_grid, r.profile.species.size(), std::max(1, o.grid_offset_steps), r.shares);
  r.main = bins_from_counts(r, o.bin_mm, main_grid, shifted_bins(fine, 0, 0, r.profile.species.size()), o.min_coverage, o.baseline);
  for (const auto& sp : r.main.stats.species)
    if (!(sp.mean > 0))
      r.warnings.push_back("species " + sp.name + " is in no bin: its CoV is undefined (written as null)");
  if (!r.main.baseline)
    r.baseline_note = "no random-mixture baseline: the profile gives no particle diameter (set diameter_mm or --diameter-mm)";
  for (double b : o.bin_sweep_mm) {
    try {
      r.sweep.push_back(bin_at(r, b, o.min_coverage, o.baseline));
    } catch (const core::InputError& e) {
      // the sweep's own sizes are at fault, not --bin-mm
      if (e.where() != "--bin-mm") throw;
      throw core::InputError("--bin-sweep", e.message());
    }
  }
  if (o.grid_offset_steps > 0) {
    std::vector<std::string> names;
    for (const auto& sp : r.profile.species) names.push_back(sp.name);
    r.grid_offsets = grid_offsets_from_cells(fine, r.main.bin_mm, names, o.min_coverage);
  }
  surface_and_repose(r);
  return r;
}

}  // namespace analysis
