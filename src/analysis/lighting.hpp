// Corrections for uneven lighting before classification.
#pragma once
#include <opencv2/core.hpp>

namespace analysis {

// Grey-world white balance over the ROI: scales B, G, R so their means are equal.
cv::Mat3b white_balance_grey_world(const cv::Mat3b& bgr, const cv::Mat1b& roi);
// Flat-field with a reference image of the empty box / a white card under the same light:
// out = in × mean(flat) / flat, per channel (flat is resized to the image if needed).
cv::Mat3b flat_field(const cv::Mat3b& bgr, const cv::Mat3b& flat);
// Flat-field estimated from the image itself: the lightness (CIELAB L) is divided by its
// own large-scale trend (a Gaussian blur with sigma = 1/8 of the ROI's larger side, over
// particle pixels only), which removes light gradients much wider than the bins while
// keeping each pixel's chroma.
cv::Mat3b flat_field_auto(const cv::Mat3b& bgr, const cv::Mat1b& roi);

// Glare (a lamp reflected on the front wall) as an added white veil: in v = (1 - w) u + w 255
// the veil's share w is read from the darkest channel of the darkest pixels nearby (a dark
// backing or the gaps between particles, which without glare sit at the background's darkest
// channel `floor`): the minimum over a window of `window_px`, then a Gaussian of the same
// size. Returns w per pixel, in [0, 0.9], for remove_veil. Needs a dark pixel within every
// window (gaps between particles, or the backing).
cv::Mat1f glare_veil(const cv::Mat3b& bgr, double window_px, double floor);

// The same veil read from a photo of the empty box under the same lamp, taken like the image
// (same camera, same place; the glare is the wall's, whatever lies behind it): its darkest
// channel, smoothed by a Gaussian of `smooth_px` against the sensor's noise, is the backing's
// `floor` lifted to floor (1 - w) + 255 w. Returns w per pixel, in [0, 0.9]. Unlike
// glare_veil it needs no dark pixel in the heap, so it also serves species that differ in
// brightness only (a grey camera).
cv::Mat1f glare_veil_from_reference(const cv::Mat3b& empty, double smooth_px, double floor);

// Each pixel and channel given u = (v - 255 w) / (1 - w) for the veil's share w per pixel.
cv::Mat3b remove_veil(const cv::Mat3b& bgr, const cv::Mat1f& share);

}  // namespace analysis
