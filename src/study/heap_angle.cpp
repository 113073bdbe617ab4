#include "study/heap_angle.hpp"

#include <fstream>

#include "analysis/snapshot_bodies.hpp"
#include "core/error.hpp"
#include "snapshot/snapshot.hpp"

namespace study {

namespace {
HeapAngle measure(const std::filesystem::path& snap_file, const std::filesystem::path& summary, bool summary_required, double value) {
  const auto snap = snapshot::read_snapshot(snap_file);
  const auto r = analysis::snapshot_repose(analysis::snapshot_bodies(snap));
  HeapAngle h;
  h.value = value;
  h.run_dir = snap_file.parent_path();
  if (r.repose.left) h.left_deg = r.repose.left->angle_deg;
  if (r.repose.right) h.right_deg = r.repose.right->angle_deg;
  if (!h.left_deg && !h.right_deg)
    throw core::RunError(snap_file.string() + ": the settled bodies have no flank to fit (no heap formed)");
  h.angle_deg = h.left_deg && h.right_deg ? 0.5 * (*h.left_deg + *h.right_deg) : (h.left_deg ? *h.left_deg : *h.right_deg);
  h.peak_height_mm = r.repose.peak_height_mm;
  if (!summary_required && !std::filesystem::is_regular_file(summary)) return h;
  std::ifstream in(summary);
  try {
    const auto s = nlohmann::json::parse(in);
    h.bodies = s.value("bodies", std::size_t(0));
    h.spheres = s.value("spheres", std::size_t(0));
    h.time_step = s.value("time_step", 0.0);
    h.steps = s.value("steps", std::int64_t(0));
    h.wall_s = summary_wall_seconds(s);
  } catch (const nlohmann::json::exception& e) {
    throw core::RunError(summary.string() + ": unreadable (" + e.what() + ")");
  }
  return h;
}
}  // namespace

double summary_wall_seconds(const nlohmann::json& summary) {
  const auto whole = summary.find("wall_seconds_whole_run");
  if (whole != summary.end() && whole->is_number()) return whole->get<double>();
  return summary.value("wall_seconds", 0.0);
}

HeapAngle measure_heap(const std::filesystem::path& run_dir, double value) {
  return measure(run_dir / "final.snap", run_dir / "summary.json", true, value);
}

HeapAngle measure_snapshot(const std::filesystem::path& snapshot, double value) {
  auto summary = snapshot.parent_path() / (snapshot.stem().string() + ".summary.json");
  if (!std::filesystem::is_regular_file(summary) && snapshot.filename() == "final.snap") summary = snapshot.parent_path() / "summary.json";
  return measure(snapshot, summary, false, value);
}

nlohmann::json heap_json(const HeapAngle& h, const std::string& value_key) {
  auto opt = [](const std::optional<double>& v) -> nlohmann::json { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{value_key, h.value},   {"angle_left", opt(h.left_deg)}, {"angle_right", opt(h.right_deg)},
          {"angle", h.angle_deg}, {"peak_height_mm", h.peak_height_mm}, {"bodies", h.bodies},
          {"spheres", h.spheres}, {"time_step", h.time_step},      {"steps", h.steps},
          {"wall_seconds", h.wall_s}, {"run", h.run_dir.string()}};
}

}  // namespace study
