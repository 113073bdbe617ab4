// `segheap analyse` as a library call: image in, calibrated bins, CoV and baseline out.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/box_corners.hpp"
#include "analysis/calibration.hpp"
#include "analysis/colour_profile.hpp"
#include "analysis/colour_unmix.hpp"
#include "analysis/transparent_split.hpp"
#include "analysis/grey_levels.hpp"
#include "analysis/grid_offsets.hpp"
#include "analysis/jpeg_colour.hpp"
#include "analysis/jpeg_decode.hpp"
#include "analysis/random_mixture.hpp"
#include "analysis/repose.hpp"
#include "analysis/segmentation.hpp"
#include "analysis/square_bins.hpp"

namespace analysis {

enum class FlatField { None, Auto, Reference };

struct AnalyseOptions {
  std::filesystem::path image;
  // pre-segmented input instead of colours: (species name, binary mask file) pairs
  std::vector<std::pair<std::string, std::filesystem::path>> species_masks;
  bool mask_foreground_white = true;  // false: the species is the black pixels (ImageJ inverted LUT)
  CalibrationRequest calibration;  // its sidecar pointer is filled in by analyse()
  bool use_sidecar = true;
  std::string profile;             // file, "auto", or empty: sidecar, else assets/profiles/bp-taed.toml
  int auto_species = 2;
  std::optional<double> diameter_mm;  // overrides the profile's particle diameters
  bool white_balance = false;
  FlatField flat_field = FlatField::None;
  std::filesystem::path flat_field_image;
  double bin_mm = 10.0;
  double min_coverage = 0.9;
  std::vector<double> bin_sweep_mm;
  UnmixMode unmix = UnmixMode::Off;  // boundary pixels split by colour shares (colour_unmix.hpp)
  std::optional<TransparentOption> transparent;  // a see-through species (transparent_split.hpp); implies unmix
  bool deglare = false;            // a reflection on the wall removed as a white veil (lighting.hpp)
  // the veil read from this photo of the empty box under the same lamp instead (implies deglare)
  std::filesystem::path glare_reference;
  // how a JPEG's half-resolution colour is brought to every pixel (jpeg_decode.hpp); none:
  // guided by the brightness for a see-through species, libjpeg's otherwise
  std::optional<JpegColourUpsampling> jpeg_colour;
  // two species that differ in brightness only: where their split comes from (grey_levels.hpp);
  // unset: the photo's own threshold for such a profile, nothing for others
  std::optional<GreyThreshold> grey_threshold;
  int grid_offset_steps = 4;       // the CoV also on steps x steps shifted grids (0: not)
  BaselineOptions baseline;
};

struct BinSizeResult {
  double bin_mm = 0;
  BinGrid grid;
  std::vector<BinCounts> counts;       // every bin the heap touches
  BinStatistics stats;
  std::vector<double> particles;       // N_k estimate per used bin (empty: no baseline)
  std::optional<Baseline> baseline;
};

// The white veil a reflection on the wall added (--deglare), as taken off.
struct GlareVeil {
  std::string source;       // what the veil was read from
  double max_share = 0;     // the largest share w of white over the region of interest
  double mean_share = 0;    // its mean there
};

struct AnalysisResult {
  std::string input;
  cv::Size input_size;
  Calibration calibration;
  std::optional<FoundBox> found_box;   // the corners --corners auto found
  // a JPEG input with its colour at half resolution: its sampling and quality, and how its
  // colour was brought to every pixel
  std::optional<JpegColour> jpeg_colour;
  JpegColourUpsampling jpeg_upsampling = JpegColourUpsampling::libjpeg;
  cv::Mat3b input_preview;             // with found_box: the input, downscaled by input_preview_scale
  double input_preview_scale = 1;
  ColourProfile profile;
  std::string profile_source;
  LabelCounts label_counts;            // inside the ROI, as classified (before --unmix)
  std::optional<UnmixStats> unmix;     // when --unmix ran
  std::optional<TransparentSplit> transparent;  // when --transparent split a see-through species
  std::optional<GreySplit> grey_split;  // when two species of one hue were split by grey level
  std::optional<GlareVeil> glare;       // when --deglare took a veil off
  std::int64_t heap_px = 0;
  std::string baseline_note;           // why there is no baseline, when there is none
  // what the numbers cannot say (a species absent from every bin has no CoV to speak of)
  std::vector<std::string> warnings;
  BinSizeResult main;                  // at bin_mm
  std::vector<BinSizeResult> sweep;    // at each bin_sweep_mm size
  std::optional<GridOffsets> grid_offsets;  // the main bins' CoV over shifted grids
  Repose repose;
  // images, for the report
  cv::Mat3b image;                     // analysed (rectified, corrected) image
  cv::Mat1b labels, heap, roi;
  cv::Mat1w shares;                    // --unmix shares: each pixel's share of species 0 (colour_unmix.hpp)
};

AnalysisResult analyse(AnalyseOptions options);

// Re-bins an analysed image at another bin size (used for the sweep, and by tests).
BinSizeResult bin_at(const AnalysisResult& r, double bin_mm, double min_coverage, const BaselineOptions& baseline);

}  // namespace analysis
