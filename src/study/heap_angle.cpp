#include "study/heap_angle.hpp"

#include <fstream>

#include "analysis/snapshot_bodies.hpp"
#include "core/error.hpp"
#include "snapshot/snapshot.hpp"

namespace study {

HeapAngle measure_heap(const std::filesystem::path& run_dir, double value) {
  const auto snap = snapshot::read_snapshot(run_dir / "final.snap");
  const auto r = analysis::snapshot_repose(analysis::snapshot_bodies(snap));
  HeapAngle h;
  h.value = value;
  h.run_dir = run_dir;
  if (r.repose.left) h.left_deg = r.repose.left->angle_deg;
  if (r.repose.right) h.right_deg = r.repose.right->angle_deg;
  if (!h.left_deg && !h.right_deg)
    throw core::RunError((run_dir / "final.snap").string() + ": the settled bodies have no flank to fit (no heap formed)");
  h.angle_deg = h.left_deg && h.right_deg ? 0.5 * (*h.left_deg + *h.right_deg) : (h.left_deg ? *h.left_deg : *h.right_deg);
  h.peak_height_mm = r.repose.peak_height_mm;
  std::ifstream in(run_dir / "summary.json");
  try {
    const auto s = nlohmann::json::parse(in);
    h.bodies = s.value("bodies", std::size_t(0));
    h.spheres = s.value("spheres", std::size_t(0));
    h.time_step = s.value("time_step", 0.0);
    h.steps = s.value("steps", std::int64_t(0));
    h.wall_s = s.value("wall_seconds", 0.0);
  } catch (const nlohmann::json::exception& e) {
    throw core::RunError((run_dir / "summary.json").string() + ": unreadable (" + e.what() + ")");
  }
  return h;
}

nlohmann::json heap_json(const HeapAngle& h, const std::string& value_key) {
  auto opt = [](const std::optional<double>& v) -> nlohmann::json { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{value_key, h.value},   {"angle_left", opt(h.left_deg)}, {"angle_right", opt(h.right_deg)},
          {"angle", h.angle_deg}, {"peak_height_mm", h.peak_height_mm}, {"bodies", h.bodies},
          {"spheres", h.spheres}, {"time_step", h.time_step},      {"steps", h.steps},
          {"wall_seconds", h.wall_s}, {"run", h.run_dir.string()}};
}

}  // namespace study
