// segheap's command line: parse, call the libraries, map errors to exit codes (DESIGN.md):
// 0 success, 2 bad input, 3 the run failed, 1 anything else.
#include <csignal>
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/huge_pages.hpp"
#include "core/invocation.hpp"

int main(int argc, char** argv) {
  core::restart_with_huge_pages(argv);
  // past a file-size limit (ulimit -f) a write fails with EFBIG and is reported like a full
  // disk, instead of the process being killed half-way through its outputs
  std::signal(SIGXFSZ, SIG_IGN);
  core::set_invocation(argc, argv);
  CLI::App app{"segheap " SEGHEAP_VERSION
               " — shape-driven segregation in binary powder heaps.\n"
               "Analyse heap photos (CoV of each species' concentration over square bins, with a\n"
               "random-mixture baseline), run the DEM engine, and make test images whose answer is known."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "segheap " SEGHEAP_VERSION);
  app.footer("Run 'segheap COMMAND --help' for a command's options. Exit codes: 0 ok, 2 bad input, 3 run failed, 1 other.");
  std::map<CLI::App*, cli::Action> actions;
  auto reg = [&](cli::Action (*add)(CLI::App&)) {
    const auto before = app.get_subcommands({});
    cli::Action a = add(app);
    for (auto* sub : app.get_subcommands({}))
      if (std::find(before.begin(), before.end(), sub) == before.end()) actions[sub] = std::move(a);
  };
  reg(&cli::add_analyse);
  reg(&cli::add_demo);
  reg(&cli::add_sample);
  reg(&cli::add_simulate);
  reg(&cli::add_shape);
  reg(&cli::add_render);
  reg(&cli::add_layers);
  reg(&cli::add_compare);
  reg(&cli::add_repose);
  reg(&cli::add_export);
  reg(&cli::add_import);
  reg(&cli::add_calibrate);
  reg(&cli::add_study);
  reg(&cli::add_report);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "segheap: " << e.what() << " (see 'segheap --help')\n";
    return 2;
  }
  try {
    for (auto* sub : app.get_subcommands())
      if (actions.count(sub)) return actions[sub]();
    return 1;
  } catch (const core::InputError& e) {
    std::cerr << "segheap: error: " << e.what() << "\n";
    return 2;
  } catch (const core::RunError& e) {
    std::cerr << "segheap: run failed: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "segheap: internal error: " << e.what() << "\n";
    return 1;
  }
}
