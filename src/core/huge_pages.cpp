#include "core/huge_pages.hpp"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace core {
namespace {

bool huge_pages_available() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  // "always [madvise] never": malloc's madvise is honoured unless "[never]" is chosen
  return std::getline(in, line) && line.find("[never]") == std::string::npos;
}

bool under_valgrind() {
  // valgrind does not follow an exec by default: the restarted program would run without it
  const char* preload = std::getenv("LD_PRELOAD");
  return preload && (std::strstr(preload, "vgpreload") || std::strstr(preload, "valgrind"));
}

}  // namespace

void restart_with_huge_pages(char** argv) {
  if (std::getenv("GLIBC_TUNABLES") || under_valgrind() || !huge_pages_available()) return;
  if (setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0) != 0) return;
  execv("/proc/self/exe", argv);
  unsetenv("GLIBC_TUNABLES");  // exec failed (no /proc): go on as started
}

}  // namespace core
