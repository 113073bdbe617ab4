// Image decode and analysis: the bytes as a photo (PNG or JPEG by their signature, anything
// else as given), analysed as `segheap analyse IMAGE --mm-per-px 0.5 --bin-mm 5` with the
// shipped profile and 5 random-mixture realisations (each input fast); a JPEG's header is also
// read for its colour's sampling and quality, as `analyse --transparent` reads it, and decoded
// with its colour upsampled guided by the brightness.
#include <cstdlib>
#include "analysis/image_io.hpp"
#include "analysis/jpeg_colour.hpp"
#include "analysis/pipeline.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // the decoders refuse images over this many pixels; a small limit keeps each input fast
  setenv("SEGHEAP_MAX_IMAGE_PIXELS", "4000000", 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool jpeg = size >= 2 && data[0] == 0xff && data[1] == 0xd8;
  const auto file = fuzz::scratch_file(jpeg ? "photo.jpg" : "photo.png", data, size);
  if (jpeg) {
    const auto colour = analysis::read_jpeg_colour(file);  // never throws: nullopt for a header it cannot read
    if (colour && (colour->across < 1 || colour->down < 1 || colour->quality < 0 || colour->quality > 100)) std::abort();
    // the colour upsampled guided by the brightness (analyse --transparent, --jpeg-colour guided)
    // (through the reader's checks, the pixel limit among them)
    fuzz::expect_clean_errors([&] { analysis::IncomingImage(file, analysis::JpegColourUpsampling::guided).finish(); });
  }
  fuzz::expect_clean_errors([&] {
    analysis::AnalyseOptions o;
    o.image = file;
    o.calibration.mm_per_px = 0.5;
    o.use_sidecar = false;
    o.bin_mm = 5;
    o.baseline.realisations = 5;
    analysis::analyse(o);
  });
  return 0;
}
