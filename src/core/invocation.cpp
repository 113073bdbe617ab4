#include "core/invocation.hpp"

namespace core {
namespace {
std::string& stored() {
  static std::string s;
  return s;
}
}  // namespace

std::string shell_quote(const std::string& a) {
  if (!a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.,/:=+@%") == std::string::npos)
    return a;
  std::string o = "'";
  for (char c : a) {
    if (c == '\'') o += "'\\''";
    else o += c;
  }
  o += '\'';
  return o;
}

void set_invocation(int argc, const char* const* argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    s += shell_quote(i == 0 ? "segheap" : argv[i]);
  }
  stored() = s;
}

const std::string& invocation() { return stored(); }

}  // namespace core
