#include "report/html.hpp"

#include <cmath>
#include <cstdio>

namespace report::html {

std::string escape(std::string_view t) {
  std::string o;
  o.reserve(t.size() + 16);
  for (std::size_t i = 0; i < t.size();) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    if (c < 0x80) {
      switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        case '\'': o += "&#39;"; break;
        default:
          if (c >= 0x20 || c == '\t' || c == '\n') o += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    // a whole UTF-8 sequence, or U+FFFD for a byte that does not start one
    const int n = (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    bool ok = n > 0 && i + n <= t.size() && c != 0xC0 && c != 0xC1 && c < 0xF5;
    for (int k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(t[i + k]) & 0xC0) == 0x80;
    if (ok) {
      o.append(t.substr(i, n));
      i += n;
    } else {
      o += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return o;
}

std::string base64(std::string_view b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((b.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < b.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(b[i]) << 16 | static_cast<unsigned char>(b[i + 1]) << 8 |
                       static_cast<unsigned char>(b[i + 2]);
    o += k[v >> 18], o += k[(v >> 12) & 63], o += k[(v >> 6) & 63], o += k[v & 63];
  }
  if (i < b.size()) {
    unsigned v = static_cast<unsigned char>(b[i]) << 16;
    if (i + 1 < b.size()) v |= static_cast<unsigned char>(b[i + 1]) << 8;
    o += k[v >> 18], o += k[(v >> 12) & 63];
    o += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
    o += '=';
  }
  return o;
}

std::string data_uri(std::string_view mime, std::string_view bytes) {
  return "data:" + std::string(mime) + ";base64," + base64(bytes);
}

std::string number(const std::optional<double>& v, int digits) {
  if (!v || !std::isfinite(*v)) return "\xE2\x80\x93";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, *v);
  return b;
}

}  // namespace report::html
