// A JPEG's colour planes brought to full resolution guided by its brightness. A camera's JPEG
// keeps brightness (Y) at every pixel and colour (Cb, Cr) once per 2 x 2 pixels (4:2:0) or
// 2 x 1 (4:2:2); libjpeg spreads each colour sample over its neighbours by fixed triangle
// weights, so a colour edge between two particles is blurred over two pixels whichever side
// of it a pixel lies. Here each full-resolution pixel takes the triangle weights of its
// nearest colour samples, each multiplied by how alike the pixel's brightness is to the mean
// brightness of the pixels that sample covers (joint bilateral upsampling: Kopf, Cohen,
// Lischinski & Uyttendaele, ACM Trans. Graph. 26 (2007) 96), so a pixel takes its colour
// from the samples on its own side of an edge that shows in brightness. Where brightness is
// flat the weights are libjpeg's triangle, and so is the colour.
#pragma once
#include <opencv2/core.hpp>

namespace analysis {

struct JpegPlanes {
  int width = 0, height = 0;   // the picture, in pixels
  int across = 2, down = 2;    // pixels per colour sample across and down (1 or 2 each)
  cv::Mat1b y, cb, cr;         // luma at every pixel, colour per sample (at least the samples
                               // covering the picture; more rows or columns are ignored)
};

// The spread of brightness (in levels of 255) over which a colour sample's weight falls by
// e^(-1/2): a particle's edge against its neighbour differs by tens of levels, JPEG's noise
// within one by a few.
constexpr double kGuidedColourSigma = 8.0;

// Rows [y0, y1) of the picture in 8-bit BGR (JFIF's full-range YCbCr conversion) into `out`
// (width x height, allocated by the caller). Needs the colour sample rows up to
// colour_rows_needed(y1) and luma rows up to y1 of `planes`.
void guided_colour_rows(const JpegPlanes& planes, int y0, int y1, cv::Mat3b& out);

// The colour sample rows (a count from the top) that rows [0, y1) read.
int colour_rows_needed(const JpegPlanes& planes, int y1);

}  // namespace analysis
