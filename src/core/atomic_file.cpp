#include "core/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <random>
#include <system_error>
#include <unistd.h>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace core {
namespace {

std::string unique_suffix() {
  std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(rd() % 1000000);
}

// whether the process whose id a temporary or staging folder carries in its name has ended
// (killed before it could clean up)
bool process_gone(long pid) { return pid > 0 && pid != ::getpid() && ::kill(pid_t(pid), 0) != 0 && errno == ESRCH; }

}  // namespace

std::size_t remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  std::size_t removed = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.rfind(".tmp-");
    if (at == std::string::npos || at == 0) continue;
    // NAME.tmp-PID-N only
    const std::string tail = name.substr(at + 5);
    const auto dash = tail.find('-');
    auto digits = [](const std::string& s) { return !s.empty() && std::all_of(s.begin(), s.end(), ::isdigit); };
    if (dash == std::string::npos || !digits(tail.substr(0, dash)) || !digits(tail.substr(dash + 1))) continue;
    if (process_gone(std::strtol(tail.c_str(), nullptr, 10)) && e.is_regular_file(ec) && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

void write_file_atomic(const fs::path& path, const std::string& content) {
  fs::path tmp = path;
  tmp += ".tmp-" + unique_suffix();
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary);
    if (!out) {
      const int why = errno;  // ofstream keeps no reason; open(2) left it in errno
      throw InputError(path.string(), std::string("cannot open for writing") + (why ? std::string(": ") + std::strerror(why) : ""));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw RunError(path.string() + ": write failed (disk full, or over the file-size limit?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    const std::string why = fs::is_directory(path) ? "a folder has that name" : ec.message();
    fs::remove(tmp, ec);  // (resets ec: the reason is taken first)
    throw RunError(path.string() + ": cannot move into place: " + why);
  }
}

namespace {
// .staging-PID-N folders whose process is gone (killed before its destructor ran)
void remove_abandoned_staging(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".staging-", 0) != 0 || !it->is_directory(ec)) continue;
    if (process_gone(std::strtol(name.c_str() + 9, nullptr, 10))) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

std::vector<std::string> read_manifest(const fs::path& file) {
  std::vector<std::string> names;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.find('/') == std::string::npos && line != "." && line != "..") names.push_back(line);
  return names;
}
}  // namespace

StagedOutput::StagedOutput(fs::path out_dir, std::string set) : out_dir_(std::move(out_dir)), set_(std::move(set)) {
  std::error_code ec;
  if (!fs::exists(out_dir_)) {
    fs::create_directories(out_dir_, ec);
    if (ec) throw InputError(out_dir_.string(), "cannot create output folder: " + ec.message());
    created_out_dir_ = true;
  } else if (!fs::is_directory(out_dir_)) {
    throw InputError(out_dir_.string(), "output path exists and is not a folder");
  }
  remove_abandoned_staging(out_dir_);
  staging_ = out_dir_ / (".staging-" + unique_suffix());
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(out_dir_.string(), "cannot write in output folder: " + ec.message());
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (!committed_ && created_out_dir_ && fs::is_empty(out_dir_, ec)) fs::remove(out_dir_, ec);
}

fs::path StagedOutput::path(const std::string& name) {
  for (const auto& n : names_)
    if (n == name) return staging_ / name;
  names_.push_back(name);
  return staging_ / name;
}

void StagedOutput::write(const std::string& name, const std::string& content) {
  std::ofstream out(path(name), std::ios::binary);
  out.write(content.data(), static_cast<std::streamsize>(content.size()));
  if (!out) throw RunError((out_dir_ / name).string() + ": write failed (disk full, or over the file-size limit?)");
}

std::vector<fs::path> StagedOutput::commit() {
  // a name taken by a folder would stop the moves half-way: refuse before the first one
  for (const auto& name : names_) {
    std::error_code ec;
    if (fs::exists(staging_ / name) && fs::is_directory(out_dir_ / name, ec))
      throw InputError((out_dir_ / name).string(), "is a folder: an output file of that name cannot replace it");
  }
  std::vector<fs::path> done;
  for (const auto& name : names_) {
    std::error_code ec;
    if (!fs::exists(staging_ / name)) continue;
    fs::rename(staging_ / name, out_dir_ / name, ec);
    if (ec) throw RunError((out_dir_ / name).string() + ": cannot move into place: " + ec.message());
    done.push_back(out_dir_ / name);
  }
  if (!set_.empty()) {
    const fs::path manifest = out_dir_ / (".segheap-" + set_ + ".outputs");
    std::string placed;
    for (const auto& p : done) placed += p.filename().string() + "\n";
    for (const auto& old : read_manifest(manifest)) {
      std::error_code ec;
      if (std::find(names_.begin(), names_.end(), old) == names_.end() && fs::is_regular_file(out_dir_ / old, ec))
        fs::remove(out_dir_ / old, ec);
    }
    write_file_atomic(manifest, placed);
  }
  committed_ = true;
  return done;
}

}  // namespace core
