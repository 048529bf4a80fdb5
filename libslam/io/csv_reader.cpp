#include "io/csv_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/text_format.hpp"

namespace slam {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& file) : file_(file.string()) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError::in_file(file_, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  data_ = ss.str();
  if (data_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;  // UTF-8 byte order mark
  if (data_.find('\0') != std::string::npos)
    throw InputError::in_file(file_, "binary data (a NUL byte at byte " +
                                         std::to_string(data_.find('\0')) +
                                         "), not a CSV text file");
  std::string_view line;
  if (!next_line(line)) throw InputError::in_file(file_, "empty file (a header row is required)");
  split(line, fields_);
  for (std::string_view f : fields_) {
    if (f.empty()) fail("empty column name in header '" + echo(line) + "'");
    header_.emplace_back(f);
  }
  for (std::size_t i = 0; i < header_.size(); ++i)
    for (std::size_t j = i + 1; j < header_.size(); ++j)
      if (header_[i] == header_[j]) fail("duplicate column '" + echo(header_[i]) + "' in header");
}

bool CsvReader::next_line(std::string_view& out) {
  while (pos_ < data_.size()) {
    std::size_t end = data_.find('\n', pos_);
    if (end == std::string::npos) end = data_.size();
    std::string_view line = trim(std::string_view(data_).substr(pos_, end - pos_));
    pos_ = end + 1;
    ++line_no_;
    if (line.empty() || line.front() == '#') continue;
    out = line;
    return true;
  }
  return false;
}

int CsvReader::column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

int CsvReader::require(const std::string& name) const {
  const int c = column(name);
  if (c < 0) {
    std::string have;
    for (const auto& h : header_) have += (have.empty() ? "" : ",") + h;
    throw InputError::in_file(
        file_, "missing required column '" + name + "' (header has: " + echo(have) + ")");
  }
  return c;
}

bool CsvReader::next() {
  std::string_view line;
  if (!next_line(line)) return false;
  split(line, fields_);
  if (fields_.size() != header_.size())
    fail("expected " + std::to_string(header_.size()) + " fields, found " +
         std::to_string(fields_.size()));
  return true;
}

void CsvReader::fail(const std::string& what) const {
  throw InputError::at_line(file_, line_no_, what);
}

double CsvReader::number(int col) const {
  const std::string_view f = fields_.at(static_cast<std::size_t>(col));
  double v = 0;
  const char* first = f.data();
  if (!f.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
    fail("column '" + echo(header_[col], 64) + "': not a number: '" + echo(f) + "'");
  if (!std::isfinite(v))
    fail("column '" + echo(header_[col], 64) + "': not finite: '" + echo(f) + "'");
  return v;
}

long CsvReader::integer(int col) const {
  const std::string_view f = fields_.at(static_cast<std::size_t>(col));
  long v = 0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || ptr != f.data() + f.size())
    fail("column '" + echo(header_[col], 64) + "': not an integer: '" + echo(f) + "'");
  return v;
}

}  // namespace slam
