// The sidecar IMAGE.json written beside a render (DESIGN.md): what `segheap analyse` needs
// to read the image with nothing typed — view, scale, the box's bottom-left pixel, species
// names, colours and sizes, and the background colour.
#pragma once
#include <string>

#include "render/scene_frame.hpp"

namespace render {

std::string sidecar_json(const SceneFrame& frame, const std::string& style, const std::string& source);

}  // namespace render
