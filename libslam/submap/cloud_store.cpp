#include "submap/cloud_store.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <system_error>

#include "core/error.hpp"

namespace slam {
namespace {

constexpr char kMagic[9] = "BSCLOUD1";
constexpr std::uint32_t kVersion = 1;

std::filesystem::path scratch_parent(const std::filesystem::path& parent) {
  if (!parent.empty()) return parent;
  std::error_code ec;
  std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  if (ec) throw InputError("cannot find the temporary directory ($TMPDIR): " + ec.message());
  return tmp;
}

}  // namespace

void put_submap_cloud(ByteWriter& w, const Submap& m) {
  w.put<std::uint64_t>(m.cloud.points.size());
  for (const Eigen::Vector3d& p : m.cloud.points)
    for (int i = 0; i < 3; ++i) w.put<double>(p[i]);
  w.put_bool(m.cloud.has_sensor_covariances());
  if (m.cloud.has_sensor_covariances())
    for (const Eigen::Matrix3d& C : m.cloud.sensor_covariances)
      for (int i = 0; i < 9; ++i) w.put<double>(C.data()[i]);
  w.put<std::uint64_t>(m.ping_of_point.size());
  for (std::uint32_t p : m.ping_of_point) w.put<std::uint32_t>(p);
}

void get_submap_cloud(ByteCursor& in, Submap& m) {
  const std::uint64_t n = in.get_count("point count", 24);
  m.cloud.points.resize(n);
  for (Eigen::Vector3d& p : m.cloud.points)
    for (int i = 0; i < 3; ++i) p[i] = in.get<double>("point");
  if (in.get_bool("covariance flag")) {
    m.cloud.sensor_covariances.resize(n);
    for (Eigen::Matrix3d& C : m.cloud.sensor_covariances)
      for (int i = 0; i < 9; ++i) C.data()[i] = in.get<double>("point covariance");
  }
  const std::size_t at = in.position();
  const std::uint64_t np = in.get_count("ping index count", 4);
  if (np != n)
    in.fail_at(at, std::to_string(np) + " ping indices for " + std::to_string(n) + " points");
  m.ping_of_point.resize(np);
  for (std::uint32_t& p : m.ping_of_point) p = in.get<std::uint32_t>("ping index");
}

CloudStore::CloudStore(const std::filesystem::path& parent) {
  const std::filesystem::path base = scratch_parent(parent);
  const std::string stem = "bathyslam-clouds-" + std::to_string(::getpid()) + "-";
  std::error_code ec;
  for (int n = 0; n < 1000; ++n) {
    const std::filesystem::path d = base / (stem + std::to_string(n));
    if (std::filesystem::create_directory(d, ec)) {
      dir_ = d;
      return;
    }
    if (ec) break;  // not "exists": the parent is missing or not writable
  }
  throw InputError::in_file(base.string(),
                            "cannot create the scratch directory for the cloud "
                            "store" +
                                (ec ? ": " + ec.message() : std::string()));
}

CloudStore::~CloudStore() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::filesystem::path CloudStore::file(int index) const {
  char name[32];
  std::snprintf(name, sizeof name, "cloud_%05d.bin", index);
  return dir_ / name;
}

void CloudStore::put(int index, Submap& m) {
  ByteWriter w;
  w.put_raw(std::string(kMagic, 8));
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(index));
  put_submap_cloud(w, m);
  w.put_checksum();
  const std::filesystem::path path = file(index);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (out) out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    if (out) out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
      throw InputError::in_file(path.string(),
                                "cannot write the scratch cloud store (disk "
                                "full, or the directory was removed?)");
    }
  }
  std::vector<Eigen::Vector3d>().swap(m.cloud.points);
  std::vector<Eigen::Matrix3d>().swap(m.cloud.sensor_covariances);
  std::vector<std::uint32_t>().swap(m.ping_of_point);
}

Submap CloudStore::load(int index, const Submap& shell) const {
  Submap m = shell;
  ByteCursor in(file(index));
  in.expect_header(kMagic, kVersion, "bathyslam scratch cloud file");
  if (in.get<std::uint32_t>("cloud index") != static_cast<std::uint32_t>(index))
    in.fail_at(12, "holds another submap's cloud than " + std::to_string(index));
  get_submap_cloud(in, m);
  in.expect_end();
  return m;
}

}  // namespace slam
