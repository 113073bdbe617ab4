// The study file (DESIGN.md, "The study"): the models to compare on one geometry, how each is
// analysed, and optionally the experiment's photo. Read and checked once: a bad file is one
// error naming the file, line and key, and nothing runs.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace study {

struct ModelCalibration {
  std::optional<std::string> target_model;  // calibrate to this model's measured angle...
  std::optional<double> target_deg;         // ...or to this angle
  std::vector<double> values{0.01, 0.05, 0.10};
  int fit_degree = 1;
};

// A model is a scenario the study runs (at its scale, once per replica), or heaps formed
// elsewhere (a segheap snapshot each, e.g. imported from LIGGGHTS dumps), analysed as they are.
struct StudyModel {
  std::string name;
  std::filesystem::path scenario;           // resolved: beside the study file, else assets/; empty with snapshots
  std::vector<std::filesystem::path> snapshots;  // resolved the same way; one per replica
  std::optional<ModelCalibration> calibrate;
  // the model its CoVs are compared with in the findings (default: its calibration target)
  std::optional<std::string> reference;
  bool from_snapshots() const { return !snapshots.empty(); }
};

struct StudyAnalysis {
  double bin_mm = 10, min_coverage = 0.9, px_per_mm = 10;
  int realisations = 100;
  unsigned long seed = 1;
  std::vector<std::string> layers{"front:0:2", "middle:7:9"};  // first: front layer, last: middle layer
};

struct StudyExperiment {
  std::filesystem::path photo;
  std::string corners;                      // "x,y;x,y;x,y;x,y" as analyse --corners
  double box_w_mm = 0, box_h_mm = 0;
  std::string unmix;                        // analyse --unmix MODE: labels, shares, or empty (off)
  bool deglare = false;                     // analyse --deglare
  std::filesystem::path glare_reference;    // analyse --glare-reference (empty: none)
  std::filesystem::path profile;            // analyse --profile (empty: analyse's default)
  std::string grey_threshold;               // analyse --grey-threshold (empty: its default)
  std::string transparent;                  // analyse --transparent NAME[=SHARE] (empty: none)
  std::string jpeg_colour;                  // analyse --jpeg-colour: guided, libjpeg (empty: its default)
};

struct StudySpec {
  std::filesystem::path file;
  std::string name;
  double scale = 1;
  int replicas = 1;
  std::vector<StudyModel> models;           // in an order where every target comes first
  StudyAnalysis analysis;
  std::optional<StudyExperiment> experiment;
};

StudySpec read_study(const std::filesystem::path& file);

}  // namespace study
