// Pieces of a self-contained HTML page: text escaped for HTML (every byte of text from a
// file goes through escape()), images as data: URIs, numbers formatted for tables.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace report::html {

// &, <, >, " and ' replaced by entities; control characters other than tab and newline
// dropped; invalid UTF-8 bytes replaced by U+FFFD (a file name may be any bytes).
std::string escape(std::string_view text);

std::string base64(std::string_view bytes);
std::string data_uri(std::string_view mime, std::string_view bytes);

// A number for a table cell: `digits` after the point, "–" for none or NaN.
std::string number(const std::optional<double>& v, int digits = 4);

}  // namespace report::html
