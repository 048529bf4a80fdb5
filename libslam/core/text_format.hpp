#pragma once
// Number-to-text for every text writer (CSV, JSON, PLY headers, g2o): std::to_chars into a
// buffer large enough for any double in fixed notation, so no value can overflow or cut a
// row. Non-finite values are written as "nan" / "inf" / "-inf" (JSON writes null instead).
#include <charconv>
#include <string>

namespace slam {

/// Appends v in fixed notation with `decimals` digits after the point.
inline void append_fixed(std::string& out, double v, int decimals) {
  char buf[400];  // DBL_MAX in fixed notation: 309 digits + sign + point + decimals (<= 17)
  if (decimals > 17) decimals = 17;
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (r.ec != std::errc()) r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  out.append(buf, r.ptr);
}

/// Appends v with the shortest text that reads back to the same double.
inline void append_shortest(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

inline void append_int(std::string& out, long long v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// v in fixed notation with `decimals` digits.
inline std::string fixed(double v, int decimals = 4) {
  std::string s;
  append_fixed(s, v, decimals);
  return s;
}

/// At most `max_bytes` of `text` for an error message, non-printable bytes as '?', with
/// "... (N bytes)" when cut: a binary or huge input is never echoed whole.
inline std::string echo(std::string_view text, std::size_t max_bytes = 200) {
  std::string s;
  for (std::size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    s += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (text.size() > max_bytes) s += "... (" + std::to_string(text.size()) + " bytes)";
  return s;
}

}  // namespace slam
