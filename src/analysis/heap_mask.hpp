// The heap region: particle pixels closed into one solid region.
#pragma once
#include <opencv2/core.hpp>

namespace analysis {

// labels: the label image; roi: analysed pixels; particle_px: a typical particle diameter
// in pixels (it sets the closing radius, so gaps between particles and unclassified
// shadows inside the bed are filled while the free surface keeps its shape). Holes are
// filled; specks smaller than 2 % of the largest component are dropped. The closing runs
// on a copy scaled so a particle is ~4 px across, which keeps it cheap on 24 MP photos.
cv::Mat1b heap_mask(const cv::Mat1b& labels, const cv::Mat1b& roi, double particle_px);

}  // namespace analysis
