// Shared by the fuzz targets. A target hands its input to one of segheap's readers the way the
// command line does (most readers take a path, so the bytes go to a scratch file first) and
// accepts exactly what the command line turns into a one-line message: core::InputError (exit 2)
// and core::RunError (exit 3). Any other exception escapes and is a finding, like a crash.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>
#include "core/error.hpp"
#include "core/hash.hpp"
#include "geometry/clump_mass.hpp"

namespace fuzz {

// A folder of this process's own, removed when the process ends normally.
inline const std::filesystem::path& scratch_dir() {
  static const struct Dir {
    std::filesystem::path path;
    Dir() : path(std::filesystem::temp_directory_path() / ("segheap-fuzz-" + std::to_string(::getpid()))) {
      std::filesystem::create_directories(path);
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } dir;
  return dir.path;
}

// The input as a file named `name` in the scratch folder.
inline std::filesystem::path scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Snapshots and checkpoints end in a checksum of everything before it, by format version
// (core/hash.hpp). A fuzzer would almost never match it, so the targets take the payload and
// append its checksum: every input reaches the parser. (The corpora hold payloads: files with
// their last 8 bytes removed.)
inline std::string with_checksum(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  std::uint32_t version = 0;
  if (bytes.size() >= 12) std::memcpy(&version, bytes.data() + 8, 4);
  const std::uint64_t h = core::file_checksum(version, bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&h), sizeof h);
  return bytes;
}

// For targets that compile scenarios: one thread, and a coarse clump mass integration, so an
// input takes milliseconds (the default resolution's accuracy is tested in tests/validation/test_clumps.cpp).
inline void fast_compile() {
  setenv("OMP_NUM_THREADS", "1", 1);
  geometry::set_integration_limits({4, 1e5, 1e6});
}

// Runs `read`, accepting the errors the command line reports as bad input or a failed run.
template <class F>
void expect_clean_errors(F&& read) {
  try {
    read();
  } catch (const core::InputError&) {
  } catch (const core::RunError&) {
  }
}

}  // namespace fuzz
