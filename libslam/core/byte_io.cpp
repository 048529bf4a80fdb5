#include "core/byte_io.hpp"

#include <fstream>
#include <iterator>
#include <sstream>

namespace slam {

std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

ByteCursor::ByteCursor(const std::filesystem::path& path) : name_(path.string()) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(name_, "cannot open");
  bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError::in_file(name_, "cannot read");
  end_ = bytes_.size();
}

void ByteCursor::fail_at(std::size_t offset, const std::string& what) const {
  throw InputError::at_byte(name_, offset, what);
}
void ByteCursor::fail(const std::string& what) const { fail_at(pos_, what); }

void ByteCursor::need(std::size_t n, const char* what) const {
  if (n > end_ - pos_)
    fail(std::string(what) + " runs past the end of the data (" + std::to_string(end_) + " bytes)");
}

bool ByteCursor::get_bool(const char* what) {
  const std::size_t at = pos_;
  const auto v = get<std::uint8_t>(what);
  if (v > 1) fail_at(at, std::string(what) + ": " + std::to_string(v) + " is not 0 or 1");
  return v == 1;
}

std::string ByteCursor::get_text(const char* what) {
  const auto n = get<std::uint32_t>(what);
  need(n, what);
  std::string s = bytes_.substr(pos_, n);
  pos_ += n;
  return s;
}

std::uint64_t ByteCursor::get_count(const char* what, std::size_t record_bytes) {
  const std::size_t at = pos_;
  const auto n = get<std::uint64_t>(what);
  const std::size_t rest = end_ - pos_;
  if (record_bytes > 0 && n > rest / record_bytes)
    fail_at(at, std::string(what) + " " + std::to_string(n) + " does not fit in the " +
                    std::to_string(rest) + " bytes left (damaged or truncated)");
  return n;
}

void ByteCursor::expect_header(const char* magic, std::uint32_t version, const char* kind) {
  if (bytes_.size() < 20 || bytes_.compare(0, 8, magic, 8) != 0)
    fail_at(0, std::string("not a ") + kind + " (magic '" + std::string(magic, 7) + "' expected" +
                   (bytes_.size() < 20 ? ", file too short" : "") + ")");
  pos_ = 8;
  const auto v = get<std::uint32_t>("version");
  if (v != version)
    fail_at(8, std::string(kind) + " version " + std::to_string(v) + ", this build reads " +
                   std::to_string(version));
  const std::size_t at = bytes_.size() - 8;
  std::uint64_t stored;
  std::memcpy(&stored, bytes_.data() + at, 8);
  if (stored != fnv1a64(bytes_.data(), at))
    fail_at(at, "checksum does not match the content (damaged or truncated file)");
  end_ = at;
}

void ByteCursor::expect_end() {
  if (pos_ != end_) fail(std::to_string(end_ - pos_) + " unexpected bytes before the checksum");
}

void put_pose(ByteWriter& w, const Eigen::Isometry3d& T) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) w.put<double>(T.matrix()(r, c));
}

Eigen::Isometry3d get_pose(ByteCursor& in, const char* what) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = in.get<double>(what);
  return T;
}

}  // namespace slam
