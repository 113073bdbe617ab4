// The command line this process was started with, quoted so it can be pasted back into a
// shell: results record it as how their numbers were obtained.
#pragma once
#include <string>

namespace core {

void set_invocation(int argc, const char* const* argv);
const std::string& invocation();  // empty until set

// One argument quoted for a POSIX shell where it needs it ('...' with ' escaped).
std::string shell_quote(const std::string& arg);

}  // namespace core
