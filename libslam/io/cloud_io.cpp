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

double read_scalar(const unsigned char* p, const Field& f, bool big_endian) {
  unsigned char b[8];
  std::memcpy(b, p, f.size);
  if (big_endian) std::reverse(b, b + f.size);
  switch (f.kind) {
    case 'f':
      if (f.size == 4) {
        float v;
        std::memcpy(&v, b, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    case 'i': {
      std::int64_t v = 0;
      if (f.size == 1)
        v = static_cast<std::int8_t>(b[0]);
      else if (f.size == 2) {
        std::int16_t t;
        std::memcpy(&t, b, 2);
        v = t;
      } else if (f.size == 4) {
        std::int32_t t;
        std::memcpy(&t, b, 4);
        v = t;
      } else {
        std::memcpy(&v, b, 8);
      }
      return static_cast<double>(v);
    }
    default: {
      std::uint64_t v = 0;
      std::memcpy(&v, b, f.size);
      return static_cast<double>(v);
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

PointCloud read_ply(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::vector<unsigned char> data = slurp(path);
  std::vector<std::string> lines;
  const std::size_t body = header_lines(data, "end_header", file, &lines);
  if (lines.empty() || lines[0] != "ply") throw InputError::at_line(file, 1, "not a PLY file");
  std::string format;
  std::size_t vertices = 0;
  bool in_vertex = false, vertex_seen = false, after_vertex_elements = false;
  std::vector<Field> props;
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const auto t = tokens(lines[l]);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format" && t.size() >= 2)
      format = t[1];
    else if (t[0] == "element" && t.size() >= 3) {
      if (vertex_seen && !in_vertex) after_vertex_elements = true;
      in_vertex = t[1] == "vertex";
      if (in_vertex) {
        if (vertex_seen) throw InputError::at_line(file, l + 1, "second vertex element");
        vertex_seen = true;
        double n;
        if (!parse_double(t[2], &n) || n < 0)
          throw InputError::at_line(file, l + 1, "bad vertex count '" + t[2] + "'");
        vertices = static_cast<std::size_t>(n);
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
  (void)after_vertex_elements;
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < props.size(); ++i) {
    if (props[i].name == "x") ix = static_cast<int>(i);
    if (props[i].name == "y") iy = static_cast<int>(i);
    if (props[i].name == "z") iz = static_cast<int>(i);
  }
  if (!vertex_seen || ix < 0 || iy < 0 || iz < 0)
    throw InputError::in_file(file, "no vertex element with x, y, z properties");
  PointCloud c;
  c.points.reserve(vertices);
  if (format == "ascii") {
    std::size_t pos = body;
    long line = static_cast<long>(lines.size());
    while (c.size() < vertices) {
      ++line;
      if (pos >= data.size())
        throw InputError::at_line(file, line,
                                  "file ends after " + std::to_string(c.size()) + " of " +
                                      std::to_string(vertices) + " vertices");
      std::size_t e = pos;
      while (e < data.size() && data[e] != '\n') ++e;
      const auto t = tokens(std::string(data.begin() + pos, data.begin() + e));
      pos = e + 1;
      if (t.empty()) continue;
      if (t.size() < props.size())
        throw InputError::at_line(file, line,
                                  "expected " + std::to_string(props.size()) + " values, got " +
                                      std::to_string(t.size()));
      double v[3];
      const int id[3] = {ix, iy, iz};
      for (int k = 0; k < 3; ++k)
        if (!parse_double(t[id[k]], &v[k]))
          throw InputError::at_line(file, line, "bad number '" + t[id[k]] + "'");
      add_point(&c, v[0], v[1], v[2], file, line);
    }
  } else if (format == "binary_little_endian" || format == "binary_big_endian") {
    const bool big = format == "binary_big_endian";
    std::size_t stride = 0;
    std::vector<std::size_t> offset(props.size());
    for (std::size_t i = 0; i < props.size(); ++i) offset[i] = stride, stride += props[i].size;
    if (data.size() < body || (data.size() - body) / stride < vertices)
      throw InputError::at_byte(file, data.size(),
                                "file ends inside the vertex data (" + std::to_string(vertices) +
                                    " vertices of " + std::to_string(stride) + " bytes expected)");
    for (std::size_t n = 0; n < vertices; ++n) {
      const unsigned char* p = data.data() + body + n * stride;
      const double x = read_scalar(p + offset[ix], props[ix], big);
      const double y = read_scalar(p + offset[iy], props[iy], big);
      const double z = read_scalar(p + offset[iz], props[iz], big);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw InputError::at_byte(file, body + n * stride, "non-finite coordinate");
      c.points.emplace_back(x, y, z);
    }
  } else {
    throw InputError::in_file(file, "unsupported PLY format '" + format + "'");
  }
  return c;
}

PointCloud read_pcd(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::vector<unsigned char> data = slurp(path);
  std::vector<std::string> lines;
  const std::size_t body = header_lines(data, "data", file, &lines);
  std::vector<Field> fields;
  std::size_t points = 0;
  std::string kind;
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
      points = static_cast<std::size_t>(n);
    } else if (key == "data" && !t.empty())
      kind = lower(t[0]);
  }
  if (sizes.size() != fields.size() || types.size() != fields.size())
    throw InputError::in_file(file, "FIELDS, SIZE and TYPE disagree in length");
  int ix = -1, iy = -1, iz = -1;
  std::size_t stride = 0;
  std::vector<std::size_t> offset(fields.size());
  std::vector<std::size_t> column(fields.size());
  std::size_t col = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    fields[i].size = std::atoi(sizes[i].c_str());
    fields[i].kind = static_cast<char>(std::tolower(types[i][0]));
    fields[i].count = counts.size() == fields.size() ? std::atoi(counts[i].c_str()) : 1;
    if (fields[i].size != 1 && fields[i].size != 2 && fields[i].size != 4 && fields[i].size != 8)
      throw InputError::in_file(file, "bad SIZE for field '" + fields[i].name + "'");
    offset[i] = stride;
    column[i] = col;
    stride += static_cast<std::size_t>(fields[i].size) * std::max(1, fields[i].count);
    col += std::max(1, fields[i].count);
    if (fields[i].name == "x") ix = static_cast<int>(i);
    if (fields[i].name == "y") iy = static_cast<int>(i);
    if (fields[i].name == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw InputError::in_file(file, "no x, y, z fields");
  PointCloud c;
  c.points.reserve(points);
  if (kind == "ascii") {
    std::size_t pos = body;
    long line = static_cast<long>(lines.size());
    while (pos < data.size() && c.size() < points) {
      ++line;
      std::size_t e = pos;
      while (e < data.size() && data[e] != '\n') ++e;
      const auto t = tokens(std::string(data.begin() + pos, data.begin() + e));
      pos = e + 1;
      if (t.empty()) continue;
      if (t.size() < col) throw InputError::at_line(file, line, "too few values");
      double v[3];
      const int id[3] = {ix, iy, iz};
      for (int k = 0; k < 3; ++k) {
        const std::string& s = t[column[id[k]]];
        if (lower(s) == "nan")
          v[k] = NAN;  // PCL marks invalid points with NaN: skipped
        else if (!parse_double(s, &v[k]))
          throw InputError::at_line(file, line, "bad number '" + s + "'");
      }
      if (std::isnan(v[0]) || std::isnan(v[1]) || std::isnan(v[2])) {
        --points;
        continue;
      }
      add_point(&c, v[0], v[1], v[2], file, line);
    }
  } else if (kind == "binary") {
    if (data.size() < body || (data.size() - body) / stride < points)
      throw InputError::at_byte(file, data.size(), "file ends inside the point data");
    for (std::size_t n = 0; n < points; ++n) {
      const unsigned char* p = data.data() + body + n * stride;
      const double x = read_scalar(p + offset[ix], fields[ix], false);
      const double y = read_scalar(p + offset[iy], fields[iy], false);
      const double z = read_scalar(p + offset[iz], fields[iz], false);
      if (std::isnan(x) || std::isnan(y) || std::isnan(z)) continue;
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw InputError::at_byte(file, body + n * stride, "non-finite coordinate");
      c.points.emplace_back(x, y, z);
    }
  } else {
    throw InputError::in_file(file, "unsupported PCD DATA '" + kind + "' (ascii or binary)");
  }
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
