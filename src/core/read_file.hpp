// A whole file read into memory with one read of its size (no stream copies: snapshots and
// checkpoints run to hundreds of MB).
#pragma once
#include <filesystem>
#include <string>

namespace core {

// The file's bytes; core::InputError(file, "cannot read the WHAT") when it cannot be read
// whole. The caller checks first that it is a regular file.
std::string read_whole_file(const std::filesystem::path& file, const std::string& what);

}  // namespace core
