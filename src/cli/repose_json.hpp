// The angle of repose of a snapshot as JSON, for summary.json and `segheap repose --json`.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/snapshot_bodies.hpp"

namespace cli {

inline nlohmann::json repose_json(const analysis::BodyRepose& r) {
  auto flank = [](const std::optional<analysis::FlankFit>& f) -> nlohmann::json {
    if (!f) return nullptr;
    return {{"angle_deg", f->angle_deg}, {"r2", f->r2}, {"points", f->points}, {"from_mm", f->from_mm}, {"to_mm", f->to_mm}};
  };
  return {{"method", "bodies: highest body top per column one mean diameter wide, line fit 15-80 % wall to peak"},
          {"left", flank(r.repose.left)},
          {"right", flank(r.repose.right)},
          {"peak_x_mm", r.repose.peak_x_mm},
          {"peak_height_mm", r.repose.peak_height_mm},
          {"bulk_packing_fraction", std::isfinite(r.packing_fraction) ? nlohmann::json(r.packing_fraction) : nlohmann::json(nullptr)},
          {"packing_method", "solid volume of the bodies a mean diameter or more below the free surface, over that region"}};
}

}  // namespace cli
