#include "snapshot/liggghts_dump.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"

namespace snapshot {

namespace {

// Ids, steps and counts are read as doubles (a dump may write 1e+06): whole numbers up to 2^53
// are exact; atom types are small.
constexpr std::int64_t kMaxId = std::int64_t(1) << 53;
constexpr std::int64_t kMaxType = 1000000;

// Columns segheap needs from a dump, by name; -1 where absent.
struct Columns {
  int id = -1, type = -1, mol = -1, radius = -1;
  std::array<int, 3> x{-1, -1, -1}, v{-1, -1, -1}, omega{-1, -1, -1};
  static Columns of(const std::vector<std::string>& names) {
    Columns c;
    for (int k = 0; k < int(names.size()); ++k) {
      const auto& n = names[k];
      if (n == "id") c.id = k;
      else if (n == "type") c.type = k;
      else if (n == "mol") c.mol = k;
      else if (n == "radius") c.radius = k;
      for (int a = 0; a < 3; ++a) {
        const std::string axis(1, char('x' + a));
        if (n == axis || n == axis + "u" || n == axis + "s") c.x[a] = k;  // x, xu (unwrapped); xs is refused below
        if (n == "v" + axis) c.v[a] = k;
        if (n == "omega" + axis) c.omega[a] = k;
      }
    }
    return c;
  }
};

void require_columns(const Columns& c, const std::vector<std::string>& names, const std::string& where) {
  for (int a = 0; a < 3; ++a)
    if (c.x[a] >= 0 && names[c.x[a]].size() == 2 && names[c.x[a]][1] == 's')
      throw core::InputError(where, "scaled coordinates (xs ys zs) are not supported: dump x y z");
  std::string missing;
  if (c.id < 0) missing += " id";
  if (c.type < 0) missing += " type";
  for (int a = 0; a < 3; ++a)
    if (c.x[a] < 0) missing += std::string(" ") + char('x' + a);
  if (c.radius < 0) missing += " radius";
  if (!missing.empty()) throw core::InputError(where, "the dump lacks the column(s)" + missing + " (segheap export liggghts writes them)");
}

bool all3(const std::array<int, 3>& a) { return a[0] >= 0 && a[1] >= 0 && a[2] >= 0; }

// --- dump custom (text): ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS columns...
std::vector<DumpFrame> read_text_dump(std::istream& in, const std::string& file, std::uintmax_t file_bytes) {
  std::vector<DumpFrame> frames;
  std::string line;
  int lineno = 0;
  auto next = [&](const char* what) -> std::string& {
    if (!std::getline(in, line)) throw core::InputError(file, std::string("cut short: expected ") + what + " after line " + std::to_string(lineno));
    ++lineno;
    return line;
  };
  auto where = [&] { return file + ":" + std::to_string(lineno); };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0)
      throw core::InputError(where(), "expected \"ITEM: TIMESTEP\" (not a LIGGGHTS dump custom file?)");
    DumpFrame f;
    f.step = core::whole_number(core::parse_double(next("the timestep"), where()), where(), "the timestep", 0, kMaxId);
    if (next("ITEM: NUMBER OF ATOMS").rfind("ITEM: NUMBER OF ATOMS", 0) != 0)
      throw core::InputError(where(), "expected \"ITEM: NUMBER OF ATOMS\"");
    const double n_atoms = double(core::whole_number(core::parse_double(next("the number of atoms"), where()), where(),
                                                     "the number of atoms", 0, kMaxId));
    if (next("ITEM: BOX BOUNDS").rfind("ITEM: BOX BOUNDS", 0) != 0) throw core::InputError(where(), "expected \"ITEM: BOX BOUNDS\"");
    for (int k = 0; k < 3; ++k) next("the box bounds");
    if (next("ITEM: ATOMS").rfind("ITEM: ATOMS", 0) != 0) throw core::InputError(where(), "expected \"ITEM: ATOMS ...\"");
    std::vector<std::string> names;
    {
      std::istringstream h(line.substr(11));
      for (std::string w; h >> w;) names.push_back(w);
    }
    const Columns c = Columns::of(names);
    require_columns(c, names, where());
    f.has_mol = c.mol >= 0;
    f.has_velocity = all3(c.v);
    f.has_omega = all3(c.omega);
    // every value of a row takes at least two bytes (a digit and a separator): a count the
    // file cannot hold is refused before anything is allocated for it
    if (n_atoms * 2 * double(names.size()) > double(file_bytes))
      throw core::InputError(where(), "claims " + core::one_line(std::to_string(std::int64_t(std::min(n_atoms, 9e18)))) +
                                          " atoms, more rows than the file's " + std::to_string(file_bytes) + " bytes can hold");
    f.atoms.reserve(std::size_t(n_atoms));
    std::vector<double> vals(names.size());
    for (std::int64_t i = 0; i < std::int64_t(n_atoms); ++i) {
      std::istringstream row(next("an atom row"));
      std::string tok;
      for (std::size_t k = 0; k < names.size(); ++k) {
        if (!(row >> tok)) throw core::InputError(where(), "row has " + std::to_string(k) + " values, the header names " + std::to_string(names.size()));
        vals[k] = core::parse_double(tok, where());  // strtod: LIGGGHTS's denormals (6.5e-319) read
      }
      DumpAtom a;
      a.id = core::whole_number(vals[c.id], where(), "id", 0, kMaxId);
      a.type = int(core::whole_number(vals[c.type], where(), "type", 0, kMaxType));
      if (f.has_mol) a.mol = core::whole_number(vals[c.mol], where(), "mol", 0, kMaxId);
      a.radius = vals[c.radius];
      for (int k = 0; k < 3; ++k) {
        a.x[k] = vals[c.x[k]];
        if (f.has_velocity) a.v[k] = vals[c.v[k]];
        if (f.has_omega) a.omega[k] = vals[c.omega[k]];
      }
      f.atoms.push_back(a);
    }
    frames.push_back(std::move(f));
  }
  if (frames.empty()) throw core::InputError(file, "holds no frames");
  return frames;
}

// --- custom/vtk legacy (ASCII POLYDATA): POINTS, then POINT_DATA fields (FIELD or SCALARS/VECTORS)
DumpFrame read_vtk_dump(std::istream& in, const std::string& file) {
  std::vector<std::string> tok;
  for (std::string w; in >> w;) tok.push_back(w);
  std::size_t i = 0;
  auto need = [&](std::size_t n) {
    if (i + n > tok.size()) throw core::InputError(file, "cut short");
  };
  auto find = [&](const std::string& w) {
    while (i < tok.size() && tok[i] != w) ++i;
    if (i == tok.size()) throw core::InputError(file, "no " + w + " section (not a LIGGGHTS custom/vtk particle file?)");
  };
  find("POINTS");
  need(3);
  // (every point takes three tokens: a count beyond what the file holds is refused before allocating)
  const auto n = std::size_t(core::whole_number(core::parse_double(tok[i + 1], file), file, "the POINTS count", 0,
                                                std::int64_t(tok.size() / 3)));
  i += 3;
  need(3 * n);
  std::vector<double> points(3 * n);
  for (std::size_t k = 0; k < 3 * n; ++k) points[k] = core::parse_double(tok[i + k], file);
  i += 3 * n;
  if (n == 0) throw core::InputError(file, "holds no particles");
  find("POINT_DATA");
  i += 2;
  std::map<std::string, std::vector<double>> fields;
  auto read_values = [&](const std::string& name, std::size_t count) {
    need(count);
    auto& v = fields[name];
    v.resize(count);
    for (std::size_t k = 0; k < count; ++k) v[k] = core::parse_double(tok[i + k], file + ": field " + name);
    i += count;
  };
  while (i < tok.size()) {
    if (tok[i] == "FIELD") {
      need(3);
      const int k_fields = int(core::whole_number(core::parse_double(tok[i + 2], file), file, "the FIELD count", 0, 1000));
      i += 3;
      for (int f = 0; f < k_fields; ++f) {
        need(4);
        const std::string name = tok[i];
        const auto comps = std::size_t(core::whole_number(core::parse_double(tok[i + 1], file), file, "field " + name + "'s components", 1, 9));
        const auto tuples = std::size_t(core::whole_number(core::parse_double(tok[i + 2], file), file, "field " + name + "'s tuples", 0, kMaxId));
        if (tuples != n) throw core::InputError(file, "field " + name + " has " + std::to_string(tuples) + " values for " + std::to_string(n) + " points");
        i += 4;
        read_values(name + (comps == 3 ? "#3" : ""), comps * tuples);
      }
    } else if (tok[i] == "SCALARS" || tok[i] == "VECTORS") {
      need(3);
      const bool vec = tok[i] == "VECTORS";
      const std::string name = tok[i + 1];
      i += 3;
      if (!vec && i < tok.size() && tok[i] != "LOOKUP_TABLE" && tok[i].find_first_not_of("0123456789") == std::string::npos) ++i;
      if (!vec && i < tok.size() && tok[i] == "LOOKUP_TABLE") i += 2;
      read_values(name + (vec ? "#3" : ""), (vec ? 3 : 1) * n);
    } else {
      ++i;  // sections segheap does not use
    }
  }
  auto field = [&](const std::string& name) -> const std::vector<double>* {
    auto it = fields.find(name);
    return it == fields.end() ? nullptr : &it->second;
  };
  const auto *id = field("id"), *type = field("type"), *radius = field("radius"), *mol = field("mol");
  const auto* v = field("v#3");
  const auto* omega = field("omega#3");
  std::string missing;
  if (!id) missing += " id";
  if (!type) missing += " type";
  if (!radius) missing += " radius";
  if (!missing.empty()) throw core::InputError(file, "the VTK file lacks the field(s)" + missing + " (dump custom/vtk ... id type mol x y z vx vy vz radius)");
  DumpFrame f;
  const std::string stem = std::filesystem::path(file).stem().string();
  std::smatch m;
  static const std::regex last_number(R"((\d+)\D*$)");
  if (std::regex_search(stem, m, last_number) && m[1].length() < 18) f.step = std::stoll(m[1]);
  f.has_mol = mol != nullptr;
  f.has_velocity = v != nullptr;
  f.has_omega = omega != nullptr;
  f.atoms.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& a = f.atoms[k];
    a.id = core::whole_number((*id)[k], file, "id", 0, kMaxId);
    a.type = int(core::whole_number((*type)[k], file, "type", 0, kMaxType));
    a.radius = (*radius)[k];
    if (mol) a.mol = core::whole_number((*mol)[k], file, "mol", 0, kMaxId);
    for (int c = 0; c < 3; ++c) {
      a.x[c] = points[3 * k + c];
      if (v) a.v[c] = (*v)[3 * k + c];
      if (omega) a.omega[c] = (*omega)[3 * k + c];
    }
  }
  return f;
}

}  // namespace

std::vector<DumpFrame> read_dump(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw core::InputError(file, "no such dump file");
  if (!std::filesystem::is_regular_file(path, ec)) throw core::InputError(file, "is not a regular file (a device, a pipe or a folder?)");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (!in || ec) throw core::InputError(file, "cannot open the dump");
  std::string first;
  std::getline(in, first);
  in.seekg(0);
  if (first.rfind("# vtk DataFile", 0) == 0) {
    if (file.find("boundingBox") != std::string::npos)
      throw core::InputError(file, "a LIGGGHTS bounding-box file, not particles: give the particle .vtk files");
    return {read_vtk_dump(in, file)};
  }
  return read_text_dump(in, file, bytes);
}

}  // namespace snapshot
