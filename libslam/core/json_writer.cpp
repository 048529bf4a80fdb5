#include "core/json_writer.hpp"

#include <cmath>

#include "core/text_format.hpp"

namespace slam {

void JsonWriter::quote(std::string_view s) {
  static const char* hex = "0123456789abcdef";
  out_ += '"';
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out_ += '\\';
      out_ += ch;
    } else if (c == '\n') {
      out_ += "\\n";
    } else if (c == '\t') {
      out_ += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      out_ += "\\u00";
      out_ += hex[c >> 4];
      out_ += hex[c & 15];
    } else {
      out_ += ch;  // UTF-8 passes through
    }
  }
  out_ += '"';
}

void JsonWriter::key(std::string_view k) {
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }
  if (!k.empty()) {
    quote(k);
    out_ += ": ";
  }
}

JsonWriter& JsonWriter::begin_object(std::string_view k) { return open('{', k); }
JsonWriter& JsonWriter::begin_array(std::string_view k) { return open('[', k); }

JsonWriter& JsonWriter::open(char bracket, std::string_view k) {
  key(k);
  out_ += bracket;
  path_.emplace_back(k);
  first_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::end_object() { return close('}'); }
JsonWriter& JsonWriter::end_array() { return close(']'); }

JsonWriter& JsonWriter::close(char bracket) {
  const bool empty = first_.back();
  first_.pop_back();
  path_.pop_back();
  if (!empty) {
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }
  out_ += bracket;
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view k, double v, int decimals) {
  key(k);
  if (std::isfinite(v)) {
    append_fixed(out_, v, decimals);
  } else {
    out_ += "null";
    std::string p;
    for (const std::string& s : path_)
      if (!s.empty()) p += s + ".";
    non_finite_.push_back(p + std::string(k));
  }
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view k, long long v) {
  key(k);
  append_int(out_, v);
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view k, bool v) {
  key(k);
  out_ += v ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view k, std::string_view v) {
  key(k);
  quote(v);
  return *this;
}

}  // namespace slam
