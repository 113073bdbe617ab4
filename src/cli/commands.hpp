// Each subcommand registers its options on the app and returns the action to run.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

namespace cli {

using Action = std::function<int()>;

Action add_analyse(CLI::App& app);
Action add_sample(CLI::App& app);
Action add_demo(CLI::App& app);
Action add_simulate(CLI::App& app);
Action add_shape(CLI::App& app);
Action add_render(CLI::App& app);
Action add_layers(CLI::App& app);
Action add_compare(CLI::App& app);
Action add_repose(CLI::App& app);
Action add_export(CLI::App& app);
Action add_import(CLI::App& app);
Action add_calibrate(CLI::App& app);
Action add_study(CLI::App& app);
Action add_report(CLI::App& app);

}  // namespace cli
