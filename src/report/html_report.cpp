#include "report/html_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "analysis/image_io.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image_encode.hpp"
#include "core/invocation.hpp"
#include "core/sha256.hpp"
#include "core/text.hpp"
#include "report/html.hpp"
#include "report/svg_chart.hpp"

namespace report {
namespace fs = std::filesystem;
using nlohmann::json;
using html::escape;

namespace {

constexpr std::uintmax_t kMaxJsonBytes = 64u << 20;
constexpr int kPageImageWidth = 880;  // px: images wider than this are downscaled for the page

json read_json(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec) throw core::InputError(file.string(), "cannot be read");
  if (size > kMaxJsonBytes) throw core::InputError(file.string(), "is larger than a segheap result can be (64 MiB)");
  std::ifstream in(file);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw core::InputError(file.string(), std::string("not valid JSON: ") + e.what());
  }
}

std::optional<double> opt_number(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}
std::string text_of(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}
const json& member(const json& j, const char* key) {
  static const json null;
  return j.is_object() && j.contains(key) ? j[key] : null;
}
// the entry of an array of {name, ...} objects with this name
const json& named(const json& arr, const std::string& name) {
  static const json null;
  if (arr.is_array())
    for (const auto& e : arr)
      if (e.is_object() && text_of(e, "name") == name) return e;
  return null;
}

struct FileEntry {
  fs::path path;
  std::uintmax_t bytes = 0;
  std::string sha256;
  std::string role;
};

// What the page is being built from: its own folder (for links), the files it read (for
// provenance) and a running id for anchors.
struct Page {
  fs::path dir;
  std::vector<FileEntry> files;
  std::set<std::string> seen;
  std::vector<std::pair<std::string, std::string>> toc;  // (id, title)
  int next_id = 0;

  std::string id() { return "s" + std::to_string(++next_id); }

  void record(const fs::path& file, const std::string& role) {
    std::error_code ec;
    const auto canonical = fs::weakly_canonical(file, ec).string();
    if (!seen.insert(canonical).second) return;
    FileEntry e;
    e.path = file;
    e.role = role;
    e.bytes = fs::file_size(file, ec);
    e.sha256 = core::sha256_file_hex(file);
    files.push_back(std::move(e));
  }

  std::string link(const fs::path& file) const {
    std::error_code ec;
    auto rel = fs::relative(fs::absolute(file), fs::absolute(dir), ec);
    return ec || rel.empty() ? fs::absolute(file).string() : rel.generic_string();
  }
};

// a result file, read and listed in the provenance
json read_recorded(Page& page, const fs::path& file, const std::string& role) {
  json j = read_json(file);
  page.record(file, role);
  return j;
}

// An image for the page: small PNGs as they are, anything larger downscaled to the page's
// width (JPEG for photos, PNG for charts and maps). Empty when it cannot be decoded.
std::string embedded_image(const fs::path& file, bool photo) {
  const auto ext = file.extension().string();
  // segheap's own readers: a damaged file is refused with its reason, libpng's warnings stay off the terminal
  std::vector<unsigned char> bytes;
  cv::Mat3b img;
  try {
    bytes = analysis::read_image_bytes(file);
    img = analysis::decode_colour_preview(bytes, file, kPageImageWidth);
  } catch (const core::InputError&) {
    return {};
  }
  if (!photo && bytes.size() < (512u << 10) && (ext == ".png" || ext == ".PNG") && img.cols <= kPageImageWidth * 1.5)
    return html::data_uri("image/png", std::string(bytes.begin(), bytes.end()));
  if (img.cols > kPageImageWidth) {
    const double f = double(kPageImageWidth) / img.cols;
    cv::resize(img, img, cv::Size(), f, f, cv::INTER_AREA);
  }
  if (photo) return html::data_uri("image/jpeg", core::encode_jpeg(img, 85));
  return html::data_uri("image/png", core::encode_png(img));
}

std::string figure(Page& page, const fs::path& file, const std::string& caption, bool photo) {
  std::ostringstream s;
  const auto uri = embedded_image(file, photo);
  s << "<figure>";
  if (uri.empty())
    s << "<p class=\"missing\">" << escape(file.string()) << " could not be read as an image.</p>";
  else
    s << "<img src=\"" << uri << "\" alt=\"" << escape(caption) << "\">";
  s << "<figcaption>" << escape(caption) << " <a href=\"" << escape(page.link(file)) << "\">full size</a></figcaption></figure>\n";
  return s.str();
}

// the analysed input named in a result: as written, else relative to the result's folder
std::optional<fs::path> find_input(const std::string& input, const fs::path& folder) {
  if (input.empty()) return std::nullopt;
  std::error_code ec;
  for (const fs::path& p : {fs::path(input), folder / input, folder.parent_path() / input})
    if (fs::is_regular_file(p, ec)) return p;
  return std::nullopt;
}

std::string cov_cell(const json& v, const fs::path& result, const std::string& species, const std::string& layer) {
  std::ostringstream s;
  s << "<td class=\"cov\" data-result=\"" << escape(result.generic_string()) << "\" data-species=\"" << escape(species) << "\"";
  if (!layer.empty()) s << " data-layer=\"" << escape(layer) << "\"";
  s << ">" << html::number(v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt) << "</td>";
  return s.str();
}

// The results table of one set of bins (an analyse result or one layer): per species the
// fraction, mean, CoV, random-mixture CoV ± sd and the indices.
std::string species_table(const json& r, const fs::path& result_file, const std::string& layer) {
  std::ostringstream s;
  const json& offsets = member(r, "grid_offsets");
  s << "<table class=\"results\"><thead><tr><th>species</th><th>fraction</th><th>mean C</th><th>CoV</th>"
       "<th>random-mixture CoV \xC2\xB1 sd</th><th>CoV / random</th><th>Lacey M</th><th>Danckwerts I</th>";
  if (offsets.is_object())
    s << "<th>CoV over " << member(offsets, "steps").dump() << "\xC3\x97" << member(offsets, "steps").dump()
      << " grid offsets: mean (min\xE2\x80\x93max)</th>";
  s << "</tr></thead><tbody>\n";
  for (const auto& sp : member(r, "species")) {
    const std::string name = text_of(sp, "name");
    const json& base = named(member(member(r, "baseline"), "species"), name);
    const json& idx = named(member(member(r, "mixing_indices"), "species"), name);
    s << "<tr><th scope=\"row\">" << escape(name) << "</th><td>" << html::number(opt_number(sp, "fraction"), 3) << "</td><td>"
      << html::number(opt_number(sp, "mean"), 3) << "</td>" << cov_cell(member(sp, "cov"), result_file, name, layer) << "<td>";
    if (base.is_object()) s << html::number(opt_number(base, "cov")) << " \xC2\xB1 " << html::number(opt_number(base, "cov_sd"));
    else s << "\xE2\x80\x93";
    s << "</td><td>" << html::number(opt_number(idx, "cov_over_random"), 2) << "</td><td>" << html::number(opt_number(idx, "lacey"), 3)
      << "</td><td>" << html::number(opt_number(idx, "danckwerts"), 3) << "</td>";
    if (offsets.is_object()) {
      const json& g = named(member(offsets, "species"), name);
      s << "<td>" << html::number(opt_number(g, "mean")) << " (" << html::number(opt_number(g, "min")) << "\xE2\x80\x93"
        << html::number(opt_number(g, "max")) << ")</td>";
    }
    s << "</tr>\n";
  }
  s << "</tbody></table>\n";
  return s.str();
}

// CoV bars with the random-mixture marker and grid-offset range, for one or more result sets
struct CovSource {
  std::string label;
  const json* result;
};
std::string cov_chart(const std::string& title, const std::vector<CovSource>& sources) {
  SvgBars c;
  c.title = title;
  c.y_label = "CoV of the concentration (\xE2\x80\x93)";
  for (const auto& src : sources)
    for (const auto& sp : member(*src.result, "species"))
      if (std::find(c.groups.begin(), c.groups.end(), text_of(sp, "name")) == c.groups.end()) c.groups.push_back(text_of(sp, "name"));
  for (const auto& src : sources) {
    c.series.push_back(src.label);
    std::vector<double> v, m, sd, lo, hi;
    for (const auto& g : c.groups) {
      const json& sp = named(member(*src.result, "species"), g);
      const json& b = named(member(member(*src.result, "baseline"), "species"), g);
      const json& o = named(member(member(*src.result, "grid_offsets"), "species"), g);
      v.push_back(opt_number(sp, "cov").value_or(NAN));
      m.push_back(opt_number(b, "cov").value_or(NAN));
      sd.push_back(opt_number(b, "cov_sd").value_or(NAN));
      lo.push_back(opt_number(o, "min").value_or(NAN));
      hi.push_back(opt_number(o, "max").value_or(NAN));
    }
    c.value.push_back(v), c.marker.push_back(m), c.marker_sd.push_back(sd), c.lo.push_back(lo), c.hi.push_back(hi);
  }
  return "<figure class=\"chart\">" + svg_bars(c) + "</figure>\n";
}

std::string warnings_list(const json& r) {
  const json& w = member(r, "warnings");
  if (!w.is_array() || w.empty()) return {};
  std::ostringstream s;
  s << "<ul class=\"warnings\">";
  for (const auto& x : w) s << "<li>" << escape(x.is_string() ? x.get<std::string>() : x.dump()) << "</li>";
  s << "</ul>\n";
  return s.str();
}

std::string how_obtained(const json& r) {
  std::ostringstream s;
  const std::string cmd = text_of(r, "command");
  s << "<p class=\"how\">" << escape(text_of(r, "tool")) << " " << escape(text_of(r, "version"));
  if (!cmd.empty()) s << ": <code>" << escape(cmd) << "</code>";
  s << "</p>\n";
  return s.str();
}

std::string open_section(Page& page, const std::string& title, const fs::path& folder, int level = 2) {
  const std::string id = page.id();
  if (level == 2) page.toc.emplace_back(id, title);
  std::ostringstream s;
  s << "<section id=\"" << id << "\"><h" << level << ">" << escape(title) << "</h" << level << ">\n<p class=\"folder\">"
    << escape(page.link(folder)) << "/</p>\n";
  return s.str();
}

std::string analyse_section(Page& page, const fs::path& folder, const std::string& title, int level) {
  const fs::path file = folder / "result.json";
  const json r = read_recorded(page, file, "analyse result");
  std::ostringstream s;
  const std::string heading = title.empty() ? "Analysis of " + fs::path(text_of(r, "input")).filename().string() : title;
  s << open_section(page, heading, folder, level) << how_obtained(r);
  const json& cal = member(r, "calibration");
  s << "<p>Bins of " << html::number(opt_number(r, "bin_mm"), 1) << " mm: " << member(r, "bins_used").dump() << " used of "
    << member(r, "bins_touched").dump() << " touched (the heap covering at least " << html::number(opt_number(r, "min_coverage"), 2)
    << " of a bin). Calibration: " << escape(text_of(cal, "method")) << ", " << html::number(opt_number(cal, "mm_per_px"), 4)
    << " mm/px.";
  const json& ar = member(r, "angle_of_repose");
  auto flank = [&](const char* k) { return html::number(opt_number(member(ar, k), "angle_deg"), 1); };
  if (ar.is_object()) s << " Angle of repose: left " << flank("left") << "\xC2\xB0, right " << flank("right") << "\xC2\xB0.";
  s << "</p>\n" << species_table(r, file, "") << warnings_list(r);
  if (r.contains("baseline_note")) s << "<p class=\"note\">" << escape(text_of(r, "baseline_note")) << "</p>\n";
  s << cov_chart("CoV per species, with the random-mixture CoV of the same bins", {{heading, &r}});
  s << "<div class=\"figures\">";
  if (const auto input = find_input(text_of(r, "input"), folder)) {
    page.record(*input, "analysed image");
    s << figure(page, *input, "The analysed image: " + input->filename().string(), true);
  } else {
    s << "<p class=\"missing\">The analysed image (" << escape(text_of(r, "input")) << ") is not where the result says.</p>";
  }
  if (fs::exists(folder / "corners.png"))
    s << figure(page, folder / "corners.png", "The box interior found (--corners auto): " + text_of(member(cal, "corners_found"), "corners"), true);
  if (fs::exists(folder / "overlay.png")) s << figure(page, folder / "overlay.png", "Classification, heap outline and the bins used", true);
  for (const auto& sp : member(r, "species")) {
    const fs::path map = folder / ("map_" + core::file_safe(text_of(sp, "name")) + ".png");
    if (fs::exists(map)) s << figure(page, map, "Concentration of " + text_of(sp, "name") + " per bin", false);
  }
  s << "</div></section>\n";
  return s.str();
}

std::string layers_section(Page& page, const fs::path& folder, const std::string& title, int level) {
  const fs::path file = folder / "result.json";
  const json r = read_recorded(page, file, "layers result");
  if (const auto snap = find_input(text_of(r, "input"), folder)) page.record(*snap, "counted snapshot");
  std::ostringstream s;
  const std::string heading = title.empty() ? "Layers of " + fs::path(text_of(r, "input")).filename().string() : title;
  s << open_section(page, heading, folder, level) << how_obtained(r);
  s << "<p>Bodies counted by centre of mass in 3-D bins of thin layers parallel to the front wall (the paper's particle-number "
       "method).</p>\n";
  std::vector<CovSource> sources;
  for (const auto& l : member(r, "layers")) {
    const std::string name = text_of(member(l, "layer"), "name");
    s << "<h" << level + 1 << ">Layer " << escape(name) << ", " << html::number(opt_number(member(l, "layer"), "from_mm"), 1)
      << "\xE2\x80\x93" << html::number(opt_number(member(l, "layer"), "to_mm"), 1) << " mm from the front wall</h" << level + 1
      << ">\n<p>" << member(l, "bodies_in_layer").dump() << " bodies; bins of " << html::number(opt_number(l, "bin_mm"), 1) << " mm: "
      << member(l, "bins_used").dump() << " used of " << member(l, "bins_touched").dump() << ".</p>\n"
      << species_table(l, file, name) << warnings_list(l);
    sources.push_back({name + " layer", &l});
  }
  s << cov_chart("CoV per species and layer, with the random-mixture CoV of the same bins", sources);
  s << "<div class=\"figures\">";
  for (const auto& l : member(r, "layers"))
    for (const auto& sp : member(l, "species")) {
      const std::string layer = text_of(member(l, "layer"), "name"), name = text_of(sp, "name");
      const fs::path map = folder / ("map_" + core::file_safe(layer) + "_" + core::file_safe(name) + ".png");
      if (fs::exists(map)) s << figure(page, map, name + " in the " + layer + " layer", false);
    }
  s << "</div></section>\n";
  return s.str();
}

std::string comparison_section(Page& page, const fs::path& folder, const std::string& title, int level) {
  const fs::path file = folder / "comparison.json";
  const json c = read_recorded(page, file, "comparison");
  std::ostringstream s;
  s << open_section(page, title, folder, level);
  const json& entries = member(c, "entries");
  std::vector<std::string> species;
  for (const auto& sp : member(c, "species")) species.push_back(sp.is_string() ? sp.get<std::string>() : sp.dump());
  s << "<table class=\"results\"><thead><tr><th>source</th><th>method</th><th>bin mm</th><th>bins</th>";
  for (const auto& sp : species) s << "<th>" << escape(sp) << " CoV (random)</th><th>" << escape(sp) << " Lacey</th>";
  s << "</tr></thead><tbody>\n";
  SvgBars cov, lacey;
  cov.title = "CoV per species and source, with the random-mixture CoV and the grid-offset range";
  cov.y_label = "CoV of the concentration (\xE2\x80\x93)";
  lacey.title = "Lacey's mixing index: 0 fully segregated, 1 random";
  lacey.y_label = "Lacey index M (\xE2\x80\x93)";
  lacey.reference = 1.0;
  lacey.reference_label = "random mixture";
  cov.groups = lacey.groups = species;
  for (const auto& e : entries) {
    s << "<tr><th scope=\"row\">" << escape(text_of(e, "label")) << "</th><td>" << escape(text_of(e, "method")) << "</td><td>"
      << html::number(opt_number(e, "bin_mm"), 1) << "</td><td>" << member(e, "bins_used").dump() << "</td>";
    std::vector<double> v, m, sd, lo, hi, la;
    for (const auto& sp : species) {
      const json& x = named(member(e, "species"), sp);
      const json& b = member(x, "baseline");
      const json& g = member(x, "grid_offsets");
      s << "<td>" << html::number(opt_number(x, "cov")) << " (" << html::number(opt_number(b, "cov")) << ")</td><td>"
        << html::number(opt_number(member(x, "indices"), "lacey"), 3) << "</td>";
      v.push_back(opt_number(x, "cov").value_or(NAN));
      m.push_back(opt_number(b, "cov").value_or(NAN));
      sd.push_back(opt_number(b, "cov_sd").value_or(NAN));
      lo.push_back(opt_number(g, "min").value_or(NAN));
      hi.push_back(opt_number(g, "max").value_or(NAN));
      la.push_back(opt_number(member(x, "indices"), "lacey").value_or(NAN));
    }
    s << "</tr>\n";
    cov.series.push_back(text_of(e, "label"));
    lacey.series.push_back(text_of(e, "label"));
    cov.value.push_back(v), cov.marker.push_back(m), cov.marker_sd.push_back(sd), cov.lo.push_back(lo), cov.hi.push_back(hi);
    lacey.value.push_back(la);
  }
  s << "</tbody></table>\n";
  const json& ratios = member(c, "ratios");
  if (ratios.is_array() && !ratios.empty()) {
    s << "<table class=\"ratios\"><thead><tr><th>ratio of CoV</th><th>species</th><th>value</th></tr></thead><tbody>\n";
    for (const auto& r : ratios)
      s << "<tr><td>" << escape(text_of(r, "what")) << "</td><td>" << escape(text_of(r, "species")) << "</td><td>"
        << html::number(opt_number(r, "value"), 3) << "</td></tr>\n";
    s << "</tbody></table>\n";
  }
  s << "<figure class=\"chart\">" << svg_bars(cov) << "</figure>\n<figure class=\"chart\">" << svg_bars(lacey) << "</figure>\n</section>\n";
  return s.str();
}

std::string calibration_section(Page& page, const fs::path& folder, const std::string& title, int level) {
  const fs::path file = folder / "calibration.json";
  const json c = read_recorded(page, file, "calibration");
  std::ostringstream s;
  s << open_section(page, title, folder, level) << how_obtained(c);
  const json& sol = member(c, "solution");
  s << "<p>" << escape(text_of(c, "varied")) << ". Target angle " << html::number(opt_number(c, "target_angle"), 2)
    << "\xC2\xB0; " << escape(text_of(sol, "explanation")) << " (" << escape(text_of(sol, "status")) << ").";
  if (const auto mu = opt_number(c, "mu_r")) s << " Chosen rolling friction: <strong>" << html::number(mu, 4) << "</strong>.";
  s << "</p>\n<table class=\"results\"><thead><tr><th>rolling friction</th><th>angle, left</th><th>angle, right</th>"
       "<th>angle (mean)</th><th>bodies</th><th>steps</th><th>wall s</th></tr></thead><tbody>\n";
  SvgTrend t;
  t.title = "Angle of repose against rolling friction";
  t.x_label = "rolling friction coefficient \xCE\xBC_r (\xE2\x80\x93)";
  t.y_label = "angle of repose (\xC2\xB0)";
  t.points_label = "measured heaps";
  t.target_label = "target angle";
  for (const auto& v : member(c, "values")) {
    s << "<tr><td>" << html::number(opt_number(v, "mu_r"), 4) << "</td><td>" << html::number(opt_number(v, "angle_left"), 2)
      << "</td><td>" << html::number(opt_number(v, "angle_right"), 2) << "</td><td>" << html::number(opt_number(v, "angle"), 2)
      << "</td><td>" << member(v, "bodies").dump() << "</td><td>" << member(v, "steps").dump() << "</td><td>"
      << html::number(opt_number(v, "wall_seconds"), 0) << "</td></tr>\n";
    t.x.push_back(opt_number(v, "mu_r").value_or(NAN));
    t.y.push_back(opt_number(v, "angle").value_or(NAN));
  }
  s << "</tbody></table>\n";
  const json& coef = member(member(c, "fit"), "coefficients");
  if (coef.is_array() && !coef.empty() && !t.x.empty()) {
    const auto [lo, hi] = std::minmax_element(t.x.begin(), t.x.end());
    for (int i = 0; i <= 40; ++i) {
      const double x = *lo + (*hi - *lo) * i / 40.0;
      double y = 0, p = 1;
      for (const auto& k : coef) y += (k.is_number() ? k.get<double>() : NAN) * p, p *= x;
      t.fit_x.push_back(x), t.fit_y.push_back(y);
    }
    t.fit_label = text_of(member(c, "fit"), "kind") + " fit, r\xC2\xB2 " + html::number(opt_number(member(c, "fit"), "r2"), 2);
  }
  t.target = opt_number(c, "target_angle").value_or(NAN);
  const json& check = member(c, "check");
  if (check.is_object()) {
    t.check_x = opt_number(check, "mu_r").value_or(opt_number(c, "mu_r").value_or(NAN));
    t.check_y = opt_number(check, "angle").value_or(NAN);
  }
  s << "<figure class=\"chart\">" << svg_trend(t) << "</figure>\n</section>\n";
  return s.str();
}

std::string sections_of(Page& page, const fs::path& folder, const std::string& title, int level);

std::string study_section(Page& page, const fs::path& folder, int level) {
  const fs::path file = folder / "study.json";
  const json st = read_recorded(page, file, "study");
  std::ostringstream s;
  s << open_section(page, "Study " + text_of(st, "name"), folder, level) << how_obtained(st);
  s << "<p>Scale " << html::number(opt_number(st, "scale"), 2) << " of the paper's box and counts, " << member(st, "replicas").dump()
    << " seed(s) per model; CoVs are the mean \xC2\xB1 sd over the seeds.</p>\n";
  s << "<h" << level + 1 << ">Findings beside the paper's</h" << level + 1 << ">\n"
    << "<table class=\"findings\"><thead><tr><th>claim</th><th>this study</th><th>paper</th><th>goes the paper's way</th>"
       "<th>beyond the seed-to-seed scatter</th></tr></thead><tbody>\n";
  auto yes_no = [](const json& v) { return v.is_boolean() ? (v.get<bool>() ? "yes" : "no") : "\xE2\x80\x93"; };
  for (const auto& f : member(st, "findings"))
    s << "<tr><td>" << escape(text_of(f, "claim")) << "</td><td>" << html::number(opt_number(f, "value"), 3) << "</td><td>"
      << escape(text_of(f, "paper")) << "</td><td class=\"" << yes_no(member(f, "holds")) << "\">" << yes_no(member(f, "holds"))
      << "</td><td>" << yes_no(member(f, "beyond_scatter")) << "</td></tr>\n";
  s << "</tbody></table>\n<h" << level + 1 << ">Models</h" << level + 1 << ">\n"
    << "<table class=\"results\"><thead><tr><th>model</th><th>angle of repose (\xC2\xB0)</th><th>species</th>"
       "<th>front view CoV (random)</th><th>front layer CoV (random)</th><th>middle layer CoV (random)</th><th>wall s</th></tr>"
       "</thead><tbody>\n";
  for (const auto& m : member(st, "models")) {
    const json& ang = member(m, "angle_of_repose");
    bool first = true;
    for (const auto& sp : member(member(m, "front_view"), "species")) {
      const std::string name = text_of(sp, "name");
      s << "<tr><th scope=\"row\">" << (first ? escape(text_of(m, "name")) : "") << "</th><td>";
      if (first) s << html::number(opt_number(ang, "left"), 1) << " / " << html::number(opt_number(ang, "right"), 1);
      s << "</td><td>" << escape(name) << "</td>";
      for (const char* k : {"front_view", "front_layer", "middle_layer"}) {
        const json& x = named(member(member(m, k), "species"), name);
        const json& b = named(member(member(member(m, k), "baseline"), "species"), name);
        s << "<td>" << html::number(opt_number(x, "cov")) << " \xC2\xB1 " << html::number(opt_number(x, "cov_sd")) << " ("
          << html::number(opt_number(b, "cov")) << ")</td>";
      }
      s << "<td>" << (first ? html::number(opt_number(m, "wall_seconds"), 0) : "") << "</td></tr>\n";
      first = false;
    }
  }
  s << "</tbody></table>\n";
  // what the study wrote beside study.json: calibrations, the comparison, each heap's analyses
  std::error_code ec;
  if (fs::is_directory(folder / "calibration", ec))
    for (const auto& e : fs::directory_iterator(folder / "calibration"))
      if (fs::exists(e.path() / "calibration.json")) s << calibration_section(page, e.path(), "Calibration of " + e.path().filename().string(), level + 1);
  if (fs::exists(folder / "comparison" / "comparison.json")) s << comparison_section(page, folder / "comparison", "Comparison", level + 1);
  std::vector<fs::path> heaps;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_directory() && (fs::exists(e.path() / "front-view" / "result.json") || fs::exists(e.path() / "layers" / "result.json")))
      heaps.push_back(e.path());
  std::sort(heaps.begin(), heaps.end());
  for (const auto& h : heaps) {
    const std::string name = h.filename().string();
    if (fs::exists(h / "front-view" / "result.json")) s << analyse_section(page, h / "front-view", name + ": front view", level + 1);
    if (fs::exists(h / "layers" / "result.json")) s << layers_section(page, h / "layers", name + ": layers", level + 1);
  }
  s << "</section>\n";
  return s.str();
}

std::string sections_of(Page& page, const fs::path& folder, const std::string& title, int level) {
  const std::string kind = folder_kind(folder);
  if (kind == "study") return study_section(page, folder, level);
  if (kind == "calibration") return calibration_section(page, folder, title.empty() ? "Calibration" : title, level);
  if (kind == "comparison") return comparison_section(page, folder, title.empty() ? "Comparison" : title, level);
  if (kind == "layers") return layers_section(page, folder, title, level);
  return analyse_section(page, folder, title, level);
}

const char* kStyle = R"(
:root { --ink: #1d2430; --muted: #5b6573; --rule: #d7dce3; --band: #f3f5f8; --accent: #2b5c9e; }
* { box-sizing: border-box; }
body { font: 15px/1.5 "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: var(--ink); margin: 0; background: #fff; }
header, main, footer { max-width: 1100px; margin: 0 auto; padding: 0 28px; }
header { border-bottom: 3px solid var(--accent); padding-top: 22px; padding-bottom: 12px; }
h1 { font-size: 26px; margin: 0 0 4px; }
h2 { font-size: 20px; margin: 34px 0 6px; border-bottom: 1px solid var(--rule); padding-bottom: 4px; }
h3 { font-size: 17px; margin: 24px 0 6px; }
h4 { font-size: 15px; margin: 18px 0 4px; }
.sub, .folder, .how, figcaption { color: var(--muted); font-size: 13px; }
.folder { font-family: "DejaVu Sans Mono", monospace; margin: 0 0 6px; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: 12.5px; background: var(--band); padding: 1px 4px; word-break: break-all; }
table { border-collapse: collapse; margin: 10px 0 14px; font-size: 13.5px; }
th, td { border-bottom: 1px solid var(--rule); padding: 5px 10px; text-align: right; vertical-align: top; }
th:first-child, td:first-child { text-align: left; }
thead th { background: var(--band); font-weight: 600; border-bottom: 2px solid var(--rule); }
table.findings td:first-child { max-width: 420px; }
table.findings td, table.findings th { text-align: left; }
td.yes { color: #1d6b2f; font-weight: 600; } td.no { color: #a2302a; font-weight: 600; }
.figures { display: flex; flex-wrap: wrap; gap: 14px; }
figure { margin: 8px 0; }
.figures figure { flex: 1 1 320px; max-width: 520px; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--rule); display: block; }
figure.chart { max-width: 900px; }
svg.chart { width: 100%; height: auto; font-family: "DejaVu Sans", Arial, sans-serif; }
svg .chart-title { font-size: 14px; font-weight: 600; fill: var(--ink); }
svg .tick { font-size: 12px; fill: var(--ink); } svg .axis-label { font-size: 13px; fill: var(--ink); }
svg .legend { font-size: 12px; fill: var(--ink); }
svg .grid { stroke: #e3e7ec; stroke-width: 1; } svg .frame { fill: none; stroke: #8a94a3; stroke-width: 1; }
svg .bar { stroke: #333; stroke-width: 0.6; }
svg .marker { stroke: #000; stroke-width: 2.5; fill: none; } svg .marker-sd { stroke: #000; stroke-width: 1.2; fill: none; }
svg .range { stroke: #666; stroke-width: 1.5; fill: none; }
svg .reference { stroke: #000; stroke-width: 1.5; stroke-dasharray: 6 4; fill: none; }
svg .fit { stroke: #4477aa; stroke-width: 2; fill: none; } svg .point { fill: #4477aa; stroke: #fff; stroke-width: 1; }
svg .check { stroke: #ee6677; stroke-width: 2.5; fill: none; }
.warnings li, .missing { color: #a2302a; }
nav ol { margin: 6px 0 0; padding-left: 20px; font-size: 14px; }
nav a, a { color: var(--accent); }
dl.methods dt { font-weight: 600; margin-top: 8px; } dl.methods dd { margin: 0 0 0 18px; }
footer { border-top: 1px solid var(--rule); margin-top: 40px; padding-top: 10px; padding-bottom: 30px; }
@media print { header, main, footer { max-width: none; padding: 0 8mm; } section { break-inside: avoid-page; } a { color: inherit; } }
)";

std::string methods() {
  return "<section id=\"methods\"><h2>How the numbers are obtained</h2><dl class=\"methods\">"
         "<dt>Concentration and CoV</dt><dd>C<sub>ik</sub> = N<sub>ik</sub> / \xCE\xA3<sub>i</sub> N<sub>ik</sub> in each square bin k "
         "(pixels of an image, or bodies in a 3-D bin); \xCE\xBC<sub>i</sub> its mean over the bins used, \xCF\x83<sub>i</sub> its "
         "standard deviation (1/n) and CoV<sub>i</sub> = \xCF\x83<sub>i</sub> / \xCE\xBC<sub>i</sub>. Bins are anchored at the box's "
         "bottom-left corner and used where the heap covers at least the stated share of them.</dd>"
         "<dt>Random-mixture baseline</dt><dd>The CoV a random mixture of the same composition shows on the same bins: every bin's "
         "fraction drawn from N<sub>k</sub> particles (binomial, or normal with \xCF\x83 = \xE2\x88\x9A(P(1\xE2\x88\x92P)/N<sub>k</sub>) "
         "as the paper did), mean \xC2\xB1 sd over the realisations. N<sub>k</sub> is counted in 3-D, and estimated from the covered "
         "area over the mean projected particle area in an image.</dd>"
         "<dt>Lacey's index</dt><dd>M = (\xCF\x83\xE2\x82\x80\xC2\xB2 \xE2\x88\x92 \xCF\x83\xC2\xB2) / (\xCF\x83\xE2\x82\x80\xC2\xB2 "
         "\xE2\x88\x92 \xCF\x83<sub>R</sub>\xC2\xB2), \xCF\x83\xE2\x82\x80\xC2\xB2 = P(1\xE2\x88\x92P), \xCF\x83<sub>R</sub>\xC2\xB2 = "
         "P(1\xE2\x88\x92P)\xC2\xB7mean(1/N<sub>k</sub>): 0 fully segregated, 1 random (P. M. C. Lacey, J. Appl. Chem. 4, 1954).</dd>"
         "<dt>Danckwerts' intensity of segregation</dt><dd>I = \xCF\x83\xC2\xB2 / \xCF\x83\xE2\x82\x80\xC2\xB2: 1 fully segregated "
         "(P. V. Danckwerts, Appl. Sci. Res. A3, 1952).</dd>"
         "<dt>CoV / random</dt><dd>The CoV over the random-mixture CoV: how many times random; 1 is a random mixture.</dd>"
         "<dt>Grid offsets</dt><dd>The CoV again on grids shifted right and up by fractions of a bin: its mean and range say how much "
         "the answer depends on where the grid sits.</dd></dl></section>\n";
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return b;
}

}  // namespace

std::string folder_kind(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) throw core::InputError(folder.string(), "no such folder");
  if (fs::exists(folder / "study.json")) return "study";
  if (fs::exists(folder / "calibration.json")) return "calibration";
  if (fs::exists(folder / "comparison.json")) return "comparison";
  if (fs::exists(folder / "result.json")) {
    const std::string tool = text_of(read_json(folder / "result.json"), "tool");
    if (tool == "segheap analyse") return "analyse";
    if (tool == "segheap layers") return "layers";
    throw core::InputError((folder / "result.json").string(), "is not a result of segheap analyse or segheap layers");
  }
  throw core::InputError(folder.string(),
                         "is not a segheap output folder (no result.json, comparison.json, calibration.json or study.json)");
}

std::string html_report(const ReportOptions& o) {
  if (o.folders.empty()) throw core::InputError("report", "give at least one output folder");
  for (const auto& f : o.folders) folder_kind(f);  // every folder checked before any work
  Page page;
  page.dir = o.out.has_parent_path() ? o.out.parent_path() : fs::path(".");
  std::string body;
  for (const auto& f : o.folders) body += sections_of(page, f, "", 2);
  std::string title = o.title;
  if (title.empty()) {
    for (const auto& [id, t] : page.toc) title += (title.empty() ? "" : "; ") + t;
    if (title.size() > 120) title = title.substr(0, 117) + "...";
  }
  std::ostringstream s;
  s << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'; "
       "base-uri 'none'; form-action 'none'\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<meta name=\"generator\" content=\"segheap "
    << SEGHEAP_VERSION << "\">\n<title>segheap: " << escape(title) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n"
    << "<header><h1>Segregation in a powder heap</h1><p class=\"sub\">" << escape(title) << " \xC2\xB7 segheap " << SEGHEAP_VERSION
    << " \xC2\xB7 " << utc_now() << "</p>\n<nav><ol>";
  for (const auto& [id, t] : page.toc) s << "<li><a href=\"#" << id << "\">" << escape(t) << "</a></li>";
  s << "<li><a href=\"#methods\">How the numbers are obtained</a></li><li><a href=\"#provenance\">Provenance</a></li></ol></nav></header>\n"
    << "<main>\n" << body << methods();
  s << "<section id=\"provenance\"><h2>Provenance</h2>\n<p>Made by segheap " << SEGHEAP_VERSION << " on " << utc_now();
  if (!o.command_line.empty()) s << " with <code>" << escape(o.command_line) << "</code>";
  s << ".</p>\n<table class=\"files\"><thead><tr><th>file</th><th>what</th><th>bytes</th><th>SHA-256</th></tr></thead><tbody>\n";
  for (const auto& f : page.files)
    s << "<tr><td><code>" << escape(f.path.string()) << "</code></td><td>" << escape(f.role) << "</td><td>" << f.bytes
      << "</td><td><code>" << f.sha256 << "</code></td></tr>\n";
  s << "</tbody></table></section>\n</main>\n<footer><p class=\"sub\">segheap " << SEGHEAP_VERSION
    << ": this page is self-contained (images embedded, no scripts, no requests); the links open the full-size files beside it.</p>"
       "</footer>\n</body></html>\n";
  return s.str();
}

fs::path write_html_report(const ReportOptions& o) {
  const std::string page = html_report(o);
  std::error_code ec;
  if (o.out.has_parent_path()) fs::create_directories(o.out.parent_path(), ec);
  if (ec) throw core::InputError(o.out.string(), "cannot make its folder: " + ec.message());
  core::write_file_atomic(o.out, page);
  return o.out;
}

fs::path write_folder_report(const fs::path& folder, const std::vector<fs::path>& also) {
  ReportOptions o;
  o.folders.push_back(folder);
  std::set<std::string> seen{fs::weakly_canonical(folder).string()};
  for (const auto& f : also) {
    try {
      folder_kind(f);
    } catch (const core::InputError&) {
      continue;  // a result file outside a segheap output folder: the comparison still shows it
    }
    if (seen.insert(fs::weakly_canonical(f).string()).second) o.folders.push_back(f);
  }
  o.out = folder / "report.html";
  o.command_line = core::invocation();
  return write_html_report(o);
}

}  // namespace report
