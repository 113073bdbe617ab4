#include "core/text.hpp"

#include <cctype>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace core {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

double parse_double(const std::string& text, const std::string& where) {
  std::string t = text;
  while (!t.empty() && t.front() == ' ') t.erase(t.begin());
  while (!t.empty() && t.back() == ' ') t.pop_back();
  char* end = nullptr;
  double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v))
    throw InputError(where, "'" + text + "' is not a number");
  return v;
}

std::int64_t whole_number(double v, const std::string& where, const std::string& what, std::int64_t lo,
                          std::int64_t hi) {
  if (!(v >= double(lo) && v <= double(hi) && std::fabs(v) < 9.2e18 && v == std::floor(v)))
    throw InputError(where, what + " must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
                                ", not " + number_text(v));
  return static_cast<std::int64_t>(v);
}

std::vector<double> parse_doubles(const std::string& text, const std::string& where,
                                  std::size_t expected) {
  std::vector<double> v;
  for (const auto& part : split(text, ',')) v.push_back(parse_double(part, where));
  if (expected && v.size() != expected)
    throw InputError(where, "expected " + std::to_string(expected) + " comma-separated numbers, got '" +
                                text + "'");
  return v;
}

std::vector<std::vector<double>> parse_points(const std::string& text, const std::string& where) {
  std::vector<std::vector<double>> pts;
  for (const auto& part : split(text, ';')) pts.push_back(parse_doubles(part, where, 2));
  return pts;
}

std::string file_safe(std::string name) {
  for (auto& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return name;
}

std::string read_text_file(const std::string& path, const std::string& where, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(where, "no such file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(where, "is not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(where, "cannot read: " + ec.message());
  if (size > max_bytes)
    throw InputError(where, "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                                " a text input may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, "cannot open");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw InputError(where, "cannot read");
  return text;
}

std::string one_line(std::string text) {
  for (auto& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return text;
}

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string cov_text(double v, int digits) {
  if (std::isnan(v)) return "undefined";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace core
