#include "core/atomic_file.hpp"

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

}  // namespace

void write_file_atomic(const fs::path& path, const std::string& content) {
  fs::path tmp = path;
  tmp += ".tmp-" + unique_suffix();
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw InputError(path.string(), "cannot open for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw RunError(path.string() + ": write failed (disk full?)");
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

StagedOutput::StagedOutput(fs::path out_dir) : out_dir_(std::move(out_dir)) {
  std::error_code ec;
  if (!fs::exists(out_dir_)) {
    fs::create_directories(out_dir_, ec);
    if (ec) throw InputError(out_dir_.string(), "cannot create output folder: " + ec.message());
    created_out_dir_ = true;
  } else if (!fs::is_directory(out_dir_)) {
    throw InputError(out_dir_.string(), "output path exists and is not a folder");
  }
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
  if (!out) throw RunError((out_dir_ / name).string() + ": write failed (disk full?)");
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
  committed_ = true;
  return done;
}

}  // namespace core
