// SHA-256 (FIPS 180-4) of a byte string or a file, as 64 lowercase hex digits: the report's
// provenance names each input file by its digest.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace core {

std::string sha256_hex(std::string_view data);
// Reads the file in blocks; core::InputError naming the file when it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& file);

}  // namespace core
