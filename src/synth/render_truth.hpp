// Ground truth for photo-style renders: the same frame drawn in the analysis style, whose
// pixels are exactly one species or the background, counted into bins.
#pragma once
#include <filesystem>

#include <opencv2/core.hpp>

#include "render/render_file.hpp"

namespace synth {

// Labels (species index, analysis::kBackground) of an analysis-style render, by exact colour.
cv::Mat1b labels_of_render(const cv::Mat3b& image, const render::SceneFrame& frame);

// IMAGE.truth.json for a photo-style render: the calibration a user would give (box
// corners in the photo, box size, scale), species colours and sizes, and per-bin fractions
// and CoV at bin_mm from the analysis-style render of the same frame. Throws
// core::InputError("--truth-bin-mm") when no bin is covered to min_coverage.
std::string render_truth_json(const render::RenderRequest& request, const render::RenderedFile& photo,
                              render::Renderer& renderer, double bin_mm, double min_coverage);

}  // namespace synth
