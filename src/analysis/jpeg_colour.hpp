// What a JPEG file keeps of its picture's colour, read from its header alone: how many pixels
// share one colour (chroma) sample, and the quality its colour was quantised at. A see-through
// species is told from the other by colour alone, and its CoV reads high where the colour is
// at half resolution (README, "See-through particles"; bench/RESULTS.md).
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "analysis/jpeg_decode.hpp"

namespace analysis {

struct JpegColour {
  int across = 1, down = 1;  // pixels per colour sample: 2 x 2 in 4:2:0, 2 x 1 in 4:2:2, 1 x 1 in 4:4:4
  int quality = 0;           // 1-100 on libjpeg's scale: the one whose colour table is nearest the file's
  // "4:2:0", "4:2:2", "4:4:0", "4:4:4", or "A x B" for other samplings
  std::string sampling() const;
};

// nullopt for a file that is not a JPEG, a JPEG with no colour (one component) or one whose
// header libjpeg cannot read (the decoder names such a file).
std::optional<JpegColour> read_jpeg_colour(const std::filesystem::path& file);

// The warning `analyse --transparent` gives for a JPEG whose colour is at reduced resolution
// or quality (empty when it is at full resolution and quality 95 or more), with what the test
// renders read with the colour brought to every pixel as `how` did it.
std::string see_through_jpeg_warning(const std::string& name, const JpegColour& c, JpegColourUpsampling how);

}  // namespace analysis
