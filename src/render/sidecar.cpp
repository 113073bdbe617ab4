#include "render/sidecar.hpp"

#include <nlohmann/json.hpp>

namespace render {

std::string sidecar_json(const SceneFrame& f, const std::string& style, const std::string& source) {
  const Camera& c = f.camera;
  nlohmann::json j;
  j["what"] = "segheap render sidecar: calibration and species colours for 'segheap analyse'";
  j["source"] = source;
  j["time_s"] = f.time;
  j["view"] = to_string(c.view);
  j["style"] = style;
  j["mm_per_px"] = 1.0 / c.px_per_mm;
  const auto o = c.origin_px();
  j["origin_px"] = {o[0], o[1]};
  if (f.has_container) j["box_mm"] = {(c.x_max - c.x_min) * 1000.0, (c.z_max - c.z_min) * 1000.0};
  j["size_px"] = {c.width(), c.height()};
  if (c.view == View::Mid) j["cut_y_mm"] = c.cut_y * 1000.0;
  j["species"] = nlohmann::json::array();
  for (const auto& s : f.species)
    j["species"].push_back({{"name", s.name}, {"colour", {s.colour[0], s.colour[1], s.colour[2]}}, {"diameter_mm", s.diameter_mm}});
  j["background"] = {f.background[0], f.background[1], f.background[2]};
  return j.dump(1) + "\n";
}

}  // namespace render
