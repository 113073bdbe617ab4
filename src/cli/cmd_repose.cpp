// `segheap repose SNAPSHOT`: the angle of repose of both flanks of a settled heap.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis/snapshot_bodies.hpp"
#include "cli/commands.hpp"
#include "cli/repose_json.hpp"
#include "core/error.hpp"

namespace cli {

Action add_repose(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto json_out = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("repose", "Angle of repose of a settled heap's two flanks, from a snapshot's bodies");
  cmd->add_option("SNAPSHOT", *file, "segheap snapshot (.snap)")->required();
  cmd->add_flag("--json", *json_out, "print JSON instead of text");
  return [file, json_out] {
    const auto snap = snapshot::read_snapshot(*file);
    const auto r = analysis::snapshot_repose(analysis::snapshot_bodies(snap));
    if (r.bodies == 0) throw core::InputError(*file, "the snapshot holds no bodies");
    if (*json_out) {
      std::cout << repose_json(r).dump(1) << "\n";
      return 0;
    }
    std::printf("%s: %zu bodies, peak %.1f mm high at x = %.1f mm\n", file->c_str(), r.bodies, r.repose.peak_height_mm,
                r.repose.peak_x_mm);
    for (const auto& [name, f] : {std::pair{"left ", &r.repose.left}, std::pair{"right", &r.repose.right}}) {
      if (*f)
        std::printf("  %s flank %.1f° (line fit over x = %.1f-%.1f mm, %d columns, r² %.3f)\n", name, (*f)->angle_deg,
                    (*f)->from_mm, (*f)->to_mm, (*f)->points, (*f)->r2);
      else
        std::printf("  %s flank: none (too few surface columns between the wall and the peak)\n", name);
    }
    return 0;
  };
}

}  // namespace cli
