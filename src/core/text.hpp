// Small text helpers: parsing option values ("1.5,2", "x,y;x,y") with errors that name the
// option, and names made safe for file names.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace core {

std::vector<std::string> split(const std::string& s, char sep);
// Parses a number; throws InputError(where, ...) naming the text that is not one.
double parse_double(const std::string& text, const std::string& where);
// A count, an id or an index read from a file: a whole number from lo to hi, or
// InputError(where, ...) naming `what` (casting 1e300, -1 or NaN to an integer is undefined).
std::int64_t whole_number(double v, const std::string& where, const std::string& what, std::int64_t lo,
                          std::int64_t hi);
// "a,b,c" -> {a, b, c}; `expected` > 0 requires that many values.
std::vector<double> parse_doubles(const std::string& text, const std::string& where,
                                  std::size_t expected = 0);
// "x,y;x,y;..." -> points as {x, y} pairs.
std::vector<std::vector<double>> parse_points(const std::string& text, const std::string& where);
// A species or layer name as part of a file name: anything but letters, digits, - and _ becomes _.
std::string file_safe(std::string name);
// The whole of a text input file (a scenario, an include, a study, a profile): a regular file
// of at most `max_bytes` (default 16 MiB, far above any such file; /dev/zero or a folder is
// refused at once, never read). Throws InputError(where, ...) naming what is wrong.
std::string read_text_file(const std::string& path, const std::string& where, std::size_t max_bytes = 16u << 20);
// Text from an input written into a line-oriented file (a deck comment, an STL solid name):
// control characters (a newline would start a new line, hence a new command) become spaces.
std::string one_line(std::string text);
// A number for a message, as printf's %g writes it (1e+06, 0.1, 23.5).
std::string number_text(double v);
// A CoV for a table: `digits` decimals, or "undefined" for NaN (a species in no bin).
std::string cov_text(double v, int digits = 3);

}  // namespace core
