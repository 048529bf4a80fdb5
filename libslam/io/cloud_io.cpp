#include "io/cloud_io.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/byte_reader.hpp"

namespace slam {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<std::string> tokens(const std::string& line, const char* seps = " \t\r") {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::strchr(seps, line[i])) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::strchr(seps, line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parse_double(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// Scalar of a binary property/field: type name and byte size.
struct Field {
  std::string name;
  char kind = 'f';  // f float, i signed, u unsigned
  int size = 4;
  int count = 1;
};

// A scalar of a binary property/field at `offset` (io/byte_reader: bounds-checked).
double read_scalar(const ByteReader& r, std::size_t offset, const Field& f) {
  switch (f.kind) {
    case 'f':
      return f.size == 4 ? static_cast<double>(r.f32(offset)) : r.f64(offset);
    case 'i':
      switch (f.size) {
        case 1:
          return r.i8(offset);
        case 2:
          return r.i16(offset);
        case 4:
          return r.i32(offset);
        default:
          return static_cast<double>(r.get<std::int64_t>(offset));
      }
    default:
      switch (f.size) {
        case 1:
          return r.u8(offset);
        case 2:
          return r.u16(offset);
        case 4:
          return r.u32(offset);
        default:
          return static_cast<double>(r.get<std::uint64_t>(offset));
      }
  }
}

bool ply_type(const std::string& t, Field* f) {
  static const struct {
    const char* n;
    char k;
    int s;
  } kTypes[] = {{"char", 'i', 1},  {"int8", 'i', 1},    {"uchar", 'u', 1},  {"uint8", 'u', 1},
                {"short", 'i', 2}, {"int16", 'i', 2},   {"ushort", 'u', 2}, {"uint16", 'u', 2},
                {"int", 'i', 4},   {"int32", 'i', 4},   {"uint", 'u', 4},   {"uint32", 'u', 4},
                {"float", 'f', 4}, {"float32", 'f', 4}, {"double", 'f', 8}, {"float64", 'f', 8}};
  for (const auto& k : kTypes)
    if (t == k.n) {
      f->kind = k.k;
      f->size = k.s;
      return true;
    }
  return false;
}

std::vector<unsigned char> slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError::in_file(file.string(), "cannot open");
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), {});
}

// Reads header lines up to and including `end_token`; returns offset of the body.
std::size_t header_lines(const std::vector<unsigned char>& data, const std::string& end_token,
                         const std::string& file, std::vector<std::string>* lines) {
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::size_t e = pos;
    while (e < data.size() && data[e] != '\n') ++e;
    std::string line(data.begin() + pos, data.begin() + e);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines->push_back(line);
    pos = e + 1;
    const auto t = tokens(line);
    if (!t.empty() && lower(t[0]) == end_token) return std::min(pos, data.size());
    if (lines->size() > 10000) break;
  }
  throw InputError::at_line(file, static_cast<long>(lines->size()),
                            "header has no '" + end_token + "' line");
}

void add_point(PointCloud* c, double x, double y, double z, const std::string& file, long line) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    throw InputError::at_line(file, line, "non-finite coordinate");
  c->points.emplace_back(x, y, z);
}

// Where x, y, z sit in a record of binary or ASCII fields.
struct XyzLayout {
  std::vector<Field> fields;
  std::vector<std::size_t> offset;  // [byte] of each field in a binary record
  std::vector<std::size_t> column;  // of each field's first value in an ASCII row
  std::size_t stride = 0;           // [byte] of a binary record
  std::size_t columns = 0;          // values in an ASCII row
  int ix = -1, iy = -1, iz = -1;
};

XyzLayout layout_of(std::vector<Field> fields) {
  XyzLayout l;
  l.fields = std::move(fields);
  for (std::size_t i = 0; i < l.fields.size(); ++i) {
    const Field& f = l.fields[i];
    l.offset.push_back(l.stride);
    l.column.push_back(l.columns);
    l.stride += static_cast<std::size_t>(f.size) * std::max(1, f.count);
    l.columns += std::max(1, f.count);
    if (f.name == "x") l.ix = static_cast<int>(i);
    if (f.name == "y") l.iy = static_cast<int>(i);
    if (f.name == "z") l.iz = static_cast<int>(i);
  }
  return l;
}

// `count` binary records from `body`: points with a NaN coordinate dropped if `skip_nan`
// (PCL's invalid points), any other non-finite one an error naming its byte.
void read_binary_xyz(const std::vector<unsigned char>& data, std::size_t body, std::size_t count,
                     const XyzLayout& l, bool big_endian, bool skip_nan, const std::string& file,
                     const std::string& too_short, PointCloud* c) {
  if (data.size() < body || l.stride == 0 || (data.size() - body) / l.stride < count)
    throw InputError::at_byte(file, data.size(), too_short);
  const ByteReader r(data.data() + body, count * l.stride, big_endian);
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t at = n * l.stride;
    const double x = read_scalar(r, at + l.offset[l.ix], l.fields[l.ix]);
    const double y = read_scalar(r, at + l.offset[l.iy], l.fields[l.iy]);
    const double z = read_scalar(r, at + l.offset[l.iz], l.fields[l.iz]);
    if (skip_nan && (std::isnan(x) || std::isnan(y) || std::isnan(z))) continue;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      throw InputError::at_byte(file, body + at, "non-finite coordinate");
    c->points.emplace_back(x, y, z);
  }
}

// One text line of the body from `*pos` (advanced past it), split into tokens.
std::vector<std::string> next_row(const std::vector<unsigned char>& data, std::size_t* pos) {
  std::size_t e = *pos;
  while (e < data.size() && data[e] != '\n') ++e;
  const auto t = tokens(std::string(data.begin() + *pos, data.begin() + e));
  *pos = e + 1;
  return t;
}

struct PlyHeader {
  std::string format;
  std::size_t vertices = 0;
  XyzLayout layout;
};

PlyHeader parse_ply_header(const std::vector<std::string>& lines, const std::string& file) {
  if (lines.empty() || lines[0] != "ply") throw InputError::at_line(file, 1, "not a PLY file");
  PlyHeader h;
  bool in_vertex = false, vertex_seen = false;
  std::vector<Field> props;
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const auto t = tokens(lines[l]);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format" && t.size() >= 2)
      h.format = t[1];
    else if (t[0] == "element" && t.size() >= 3) {
      in_vertex = t[1] == "vertex";
      if (in_vertex) {
        if (vertex_seen) throw InputError::at_line(file, l + 1, "second vertex element");
        vertex_seen = true;
        double n;
        if (!parse_double(t[2], &n) || n < 0)
          throw InputError::at_line(file, l + 1, "bad vertex count '" + t[2] + "'");
        h.vertices = static_cast<std::size_t>(n);
      } else if (!vertex_seen) {
        throw InputError::at_line(file, l + 1, "elements before 'vertex' are not supported");
      }
    } else if (t[0] == "property" && in_vertex) {
      if (t.size() >= 2 && t[1] == "list")
        throw InputError::at_line(file, l + 1, "list properties on vertices are not supported");
      Field f;
      if (t.size() < 3 || !ply_type(t[1], &f))
        throw InputError::at_line(file, l + 1, "bad property '" + lines[l] + "'");
      f.name = t[2];
      props.push_back(f);
    }
  }
  h.layout = layout_of(props);
  if (!vertex_seen || h.layout.ix < 0 || h.layout.iy < 0 || h.layout.iz < 0)
    throw InputError::in_file(file, "no vertex element with x, y, z properties");
  return h;
}

void read_ply_ascii(const std::vector<unsigned char>& data, std::size_t body, long header_lines,
                    const PlyHeader& h, const std::string& file, PointCloud* c) {
  std::size_t pos = body;
  long line = header_lines;
  const XyzLayout& l = h.layout;
  while (c->size() < h.vertices) {
    ++line;
    if (pos >= data.size())
      throw InputError::at_line(file, line,
                                "file ends after " + std::to_string(c->size()) + " of " +
                                    std::to_string(h.vertices) + " vertices");
    const auto t = next_row(data, &pos);
    if (t.empty()) continue;
    if (t.size() < l.fields.size())
      throw InputError::at_line(file, line,
                                "expected " + std::to_string(l.fields.size()) + " values, got " +
                                    std::to_string(t.size()));
    double v[3];
    const int id[3] = {l.ix, l.iy, l.iz};
    for (int k = 0; k < 3; ++k)
      if (!parse_double(t[id[k]], &v[k]))
        throw InputError::at_line(file, line, "bad number '" + t[id[k]] + "'");
    add_point(c, v[0], v[1], v[2], file, line);
  }
}

PointCloud read_ply(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::vector<unsigned char> data = slurp(path);
  std::vector<std::string> lines;
  const std::size_t body = header_lines(data, "end_header", file, &lines);
  const PlyHeader h = parse_ply_header(lines, file);
  PointCloud c;
  c.points.reserve(h.vertices);
  if (h.format == "ascii") {
    read_ply_ascii(data, body, static_cast<long>(lines.size()), h, file, &c);
  } else if (h.format == "binary_little_endian" || h.format == "binary_big_endian") {
    read_binary_xyz(data, body, h.vertices, h.layout, h.format == "binary_big_endian", false, file,
                    "file ends inside the vertex data (" + std::to_string(h.vertices) +
                        " vertices of " + std::to_string(h.layout.stride) + " bytes expected)",
                    &c);
  } else {
    throw InputError::in_file(file, "unsupported PLY format '" + h.format + "'");
  }
  return c;
}

struct PcdHeader {
  std::string kind;  // DATA: ascii or binary
  std::size_t points = 0;
  XyzLayout layout;
};

PcdHeader parse_pcd_header(const std::vector<std::string>& lines, const std::string& file) {
  PcdHeader h;
  std::vector<Field> fields;
  std::vector<std::string> types, sizes, counts;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    auto t = tokens(lines[l]);
    if (t.empty() || t[0][0] == '#') continue;
    const std::string key = lower(t[0]);
    t.erase(t.begin());
    if (key == "fields") {
      for (const auto& n : t) fields.push_back(Field{n});
    } else if (key == "size")
      sizes = t;
    else if (key == "type")
      types = t;
    else if (key == "count")
      counts = t;
    else if (key == "points" && !t.empty()) {
      double n;
      if (!parse_double(t[0], &n) || n < 0)
        throw InputError::at_line(file, l + 1, "bad POINTS '" + t[0] + "'");
      h.points = static_cast<std::size_t>(n);
    } else if (key == "data" && !t.empty())
      h.kind = lower(t[0]);
  }
  if (sizes.size() != fields.size() || types.size() != fields.size())
    throw InputError::in_file(file, "FIELDS, SIZE and TYPE disagree in length");
  for (std::size_t i = 0; i < fields.size(); ++i) {
    fields[i].size = std::atoi(sizes[i].c_str());
    fields[i].kind = static_cast<char>(std::tolower(types[i][0]));
    fields[i].count = counts.size() == fields.size() ? std::atoi(counts[i].c_str()) : 1;
    if (fields[i].size != 1 && fields[i].size != 2 && fields[i].size != 4 && fields[i].size != 8)
      throw InputError::in_file(file, "bad SIZE for field '" + fields[i].name + "'");
  }
  h.layout = layout_of(fields);
  if (h.layout.ix < 0 || h.layout.iy < 0 || h.layout.iz < 0)
    throw InputError::in_file(file, "no x, y, z fields");
  return h;
}

// PCD ASCII rows; a "nan" coordinate (PCL's invalid point) drops the point.
void read_pcd_ascii(const std::vector<unsigned char>& data, std::size_t body, long header_lines,
                    PcdHeader h, const std::string& file, PointCloud* c) {
  std::size_t pos = body;
  long line = header_lines;
  const XyzLayout& l = h.layout;
  while (pos < data.size() && c->size() < h.points) {
    ++line;
    const auto t = next_row(data, &pos);
    if (t.empty()) continue;
    if (t.size() < l.columns) throw InputError::at_line(file, line, "too few values");
    double v[3];
    const int id[3] = {l.ix, l.iy, l.iz};
    for (int k = 0; k < 3; ++k) {
      const std::string& s = t[l.column[id[k]]];
      if (lower(s) == "nan")
        v[k] = NAN;
      else if (!parse_double(s, &v[k]))
        throw InputError::at_line(file, line, "bad number '" + s + "'");
    }
    if (std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2])) {
      --h.points;
      continue;
    }
    add_point(c, v[0], v[1], v[2], file, line);
  }
}

PointCloud read_pcd(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::vector<unsigned char> data = slurp(path);
  std::vector<std::string> lines;
  const std::size_t body = header_lines(data, "data", file, &lines);
  const PcdHeader h = parse_pcd_header(lines, file);
  PointCloud c;
  c.points.reserve(h.points);
  if (h.kind == "ascii")
    read_pcd_ascii(data, body, static_cast<long>(lines.size()), h, file, &c);
  else if (h.kind == "binary")
    read_binary_xyz(data, body, h.points, h.layout, false, true, file,
                    "file ends inside the point data", &c);
  else
    throw InputError::in_file(file, "unsupported PCD DATA '" + h.kind + "' (ascii or binary)");
  return c;
}

PointCloud read_csv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError::in_file(file, "cannot open");
  PointCloud c;
  std::string line;
  long n = 0;
  int ix = 0, iy = 1, iz = 2;
  // Optional per-point covariance [m^2]: columns cxx, cxy, cxz, cyy, cyz, czz (all six).
  static const char* const kCov[6] = {"cxx", "cxy", "cxz", "cyy", "cyz", "czz"};
  int icov[6] = {-1, -1, -1, -1, -1, -1};
  bool with_cov = false;
  bool first = true;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto t = tokens(line, ", \t;");
    double v;
    if (first) {
      first = false;
      if (!t.empty() && !parse_double(t[0], &v)) {  // header: find the x, y, z columns
        ix = iy = iz = -1;
        int found = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
          const std::string h = lower(t[i]);
          if (h == "x") ix = static_cast<int>(i);
          if (h == "y") iy = static_cast<int>(i);
          if (h == "z") iz = static_cast<int>(i);
          for (int k = 0; k < 6; ++k)
            if (h == kCov[k]) icov[k] = static_cast<int>(i), ++found;
        }
        if (ix < 0 || iy < 0 || iz < 0)
          throw InputError::at_line(file, n, "header has no x, y, z columns");
        if (found > 0 && found < 6)
          throw InputError::at_line(
              file, n, "covariance columns need all six of cxx, cxy, cxz, cyy, cyz, czz");
        with_cov = found == 6;
        continue;
      }
    }
    int need = std::max(ix, std::max(iy, iz)) + 1;
    for (int k = 0; with_cov && k < 6; ++k) need = std::max(need, icov[k] + 1);
    if (static_cast<int>(t.size()) < need)
      throw InputError::at_line(file, n, "expected at least " + std::to_string(need) + " columns");
    double x, y, z;
    if (!parse_double(t[ix], &x) || !parse_double(t[iy], &y) || !parse_double(t[iz], &z))
      throw InputError::at_line(file, n, "bad number in '" + line + "'");
    add_point(&c, x, y, z, file, n);
    if (with_cov) {
      double e[6];
      for (int k = 0; k < 6; ++k)
        if (!parse_double(t[icov[k]], &e[k]) || !std::isfinite(e[k]))
          throw InputError::at_line(file, n, std::string("bad ") + kCov[k] + " in '" + line + "'");
      Eigen::Matrix3d C;
      C << e[0], e[1], e[2], e[1], e[3], e[4], e[2], e[4], e[5];
      if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C, Eigen::EigenvaluesOnly)
              .eigenvalues()(0) <= 0)
        throw InputError::at_line(file, n, "covariance is not positive definite");
      c.sensor_covariances.push_back(C);
    }
  }
  return c;
}

}  // namespace

PointCloud read_point_cloud(const std::filesystem::path& file) {
  const std::string ext = lower(file.extension().string());
  PointCloud c;
  if (ext == ".ply")
    c = read_ply(file);
  else if (ext == ".pcd")
    c = read_pcd(file);
  else if (ext == ".csv" || ext == ".txt" || ext == ".xyz")
    c = read_csv(file);
  else
    throw InputError::in_file(file.string(), "unknown point-cloud extension (ply, pcd, csv)");
  if (c.empty()) throw InputError::in_file(file.string(), "no points");
  return c;
}

void write_point_cloud_csv(const std::filesystem::path& file, const PointCloud& cloud) {
  AtomicFile out(file);
  out.stream() << "x,y,z\n" << std::setprecision(10);
  for (const auto& p : cloud.points) out.stream() << p.x() << ',' << p.y() << ',' << p.z() << '\n';
  out.commit();
}

}  // namespace slam
