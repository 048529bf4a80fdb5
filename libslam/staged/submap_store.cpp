#include "staged/submap_store.hpp"

#include <cstdio>

#include "core/atomic_file.hpp"
#include "staged/byte_io.hpp"

namespace slam {
namespace {

constexpr char kMagic[9] = "BSSUBMAP";
constexpr std::uint32_t kVersion = 1;

void put_submap(ByteWriter& w, const Submap& m) {
  w.put<std::int32_t>(m.span.id);
  w.put<std::uint64_t>(m.span.first_ping);
  w.put<std::uint64_t>(m.span.last_ping);
  w.put<std::uint64_t>(m.span.anchor_ping);
  w.put<double>(m.span.track_length);
  w.put<double>(m.anchor_time);
  put_pose(w, m.T_world_submap);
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

Submap get_submap(ByteCursor& in) {
  Submap m;
  m.span.id = in.get<std::int32_t>("span id");
  m.span.first_ping = in.get<std::uint64_t>("first ping");
  m.span.last_ping = in.get<std::uint64_t>("last ping");
  m.span.anchor_ping = in.get<std::uint64_t>("anchor ping");
  m.span.track_length = in.get<double>("track length");
  m.anchor_time = in.get<double>("anchor time");
  m.T_world_submap = get_pose(in, "anchor pose");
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
  return m;
}

}  // namespace

std::filesystem::path submap_file(const std::filesystem::path& work, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "submap_%05d.bin", index);
  return work / "submaps" / name;
}

std::uint64_t write_submap_store(const std::filesystem::path& work, const SubmapSet& set) {
  std::filesystem::create_directories(work / "submaps");
  std::uint64_t hash = fnv1a64(nullptr, 0);
  for (std::size_t i = 0; i < set.submaps.size(); ++i) {
    ByteWriter w;
    w.put_raw(std::string(kMagic, 8));
    w.put<std::uint32_t>(kVersion);
    w.put<std::uint32_t>(static_cast<std::uint32_t>(i));
    put_submap(w, set.submaps[i]);
    w.put_bool(!set.truth_submaps.empty());
    if (!set.truth_submaps.empty()) put_submap(w, set.truth_submaps[i]);
    w.put_checksum();
    hash = fnv1a64(w.bytes().data(), w.bytes().size(), hash);
    AtomicFile f(submap_file(work, static_cast<int>(i)), true);
    f.stream().write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    f.commit();
  }
  return hash;
}

SubmapSet read_submap_store(const std::filesystem::path& work, int count, bool with_truth,
                            const std::vector<int>& which) {
  SubmapSet set;
  set.submaps.resize(count);
  if (with_truth) set.truth_submaps.resize(count);
  std::vector<int> all;
  if (which.empty())
    for (int i = 0; i < count; ++i) all.push_back(i);
  for (int i : which.empty() ? all : which) {
    ByteCursor in(submap_file(work, i));
    in.expect_header(kMagic, kVersion, "bathyslam submap store file");
    const auto index = in.get<std::uint32_t>("submap index");
    if (index != static_cast<std::uint32_t>(i))
      in.fail_at(12, "holds submap " + std::to_string(index) + ", expected " + std::to_string(i));
    set.submaps[i] = get_submap(in);
    const std::size_t at = in.position();
    if (in.get_bool("truth flag") != with_truth)
      in.fail_at(at, with_truth ? "has no truth copy but the plan has one"
                                : "has a truth copy but the plan has none");
    if (with_truth) set.truth_submaps[i] = get_submap(in);
    in.expect_end();
  }
  return set;
}

}  // namespace slam
