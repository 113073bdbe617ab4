#include "core/read_file.hpp"

#include <fstream>

#include "core/error.hpp"

namespace core {

std::string read_whole_file(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  if (ec || !in) throw InputError(file.string(), "cannot read the " + what);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) throw InputError(file.string(), "cannot read the " + what);
  return bytes;
}

}  // namespace core
