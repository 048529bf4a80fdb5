#pragma once
// Streaming reader for the interchange CSV files: header row required, columns
// addressed by name in any order, '#' lines and blank lines ignored. Every error
// names the file and the 1-based line.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace slam {

class CsvReader {
 public:
  /// Reads the file and its header. Throws InputError if unreadable, empty or headerless.
  explicit CsvReader(const std::filesystem::path& file);

  int column(const std::string& name) const;   ///< index, or -1 if absent
  int require(const std::string& name) const;  ///< index; throws naming the missing column
  const std::vector<std::string>& header() const { return header_; }

  /// Advances to the next data row; false at end of file. Throws on a wrong field count.
  bool next();
  /// Field of the current row as a finite number; throws "FILE:LINE: column 'c': ..." otherwise.
  double number(int col) const;
  long integer(int col) const;
  /// Field of the current row as text (trimmed).
  std::string_view text(int col) const { return fields_.at(static_cast<std::size_t>(col)); }
  long line() const { return line_no_; }
  std::size_t bytes_read() const { return pos_; }  ///< of the file, up to the current row
  std::size_t bytes_total() const { return data_.size(); }
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& what) const;  ///< throws at the current line

 private:
  bool next_line(std::string_view& out);
  std::string file_;
  std::string data_;
  std::size_t pos_ = 0;
  long line_no_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string_view> fields_;
};

}  // namespace slam
