// `segheap report`: one self-contained HTML page from any mix of analyse, layers, compare,
// calibrate and study output folders. Everything the page shows is inside it (images as
// data: URIs, charts as inline SVG, no script); its Content-Security-Policy forbids any
// request, and every text taken from a file is escaped. Full-size images are linked by
// their path relative to the page.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace report {

struct ReportOptions {
  std::vector<std::filesystem::path> folders;
  std::filesystem::path out;       // the page to write
  std::string command_line;        // how the page was made (provenance)
  std::string title;               // default: from the folders
};

// What kind of segheap output a folder holds: "study", "calibration", "comparison",
// "analyse", "layers"; core::InputError naming the folder when none.
std::string folder_kind(const std::filesystem::path& folder);

std::string html_report(const ReportOptions& o);

// Writes html_report(o) to o.out atomically (making its folder); returns o.out.
std::filesystem::path write_html_report(const ReportOptions& o);

// The page every analyse, compare, study and demo run leaves in its output folder:
// FOLDER/report.html of the folder, then of each of `also` that is a segheap output folder
// (compare's sources); the command line is this process's.
std::filesystem::path write_folder_report(const std::filesystem::path& folder, const std::vector<std::filesystem::path>& also = {});

}  // namespace report
