// `segheap report DIR...`: one self-contained HTML page from segheap output folders.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/invocation.hpp"
#include "report/html_report.hpp"

namespace cli {

namespace {
struct ReportArgs {
  std::vector<std::string> folders;
  std::string out, title;
};
}  // namespace

Action add_report(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand("report", "One self-contained HTML page from analyse, layers, compare, calibrate and study folders");
  cmd->add_option("DIR", a->folders, "output folders of segheap analyse, layers, compare, calibrate or study")->required();
  cmd->add_option("--out", a->out, "the page to write (default: DIR/report.html for one folder, else report.html)");
  cmd->add_option("--title", a->title, "the page's title (default: from the folders)");
  cmd->footer("The page embeds its images and draws its charts as SVG: it opens offline, sends no request and\n"
              "can be mailed as one file. Example:\n  segheap report out/analyse out/compare --out heap-report.html");
  return [a] {
    report::ReportOptions o;
    for (const auto& f : a->folders) o.folders.emplace_back(f);
    o.out = !a->out.empty() ? std::filesystem::path(a->out)
                            : (o.folders.size() == 1 ? o.folders.front() / "report.html" : std::filesystem::path("report.html"));
    o.title = a->title;
    o.command_line = core::invocation();
    const auto page = report::write_html_report(o);
    std::cout << "Report: " << std::filesystem::absolute(page).string() << "\n";
    return 0;
  };
}

}  // namespace cli
