#include "staged/submap_store.hpp"

#include <cstdio>

#include "core/atomic_file.hpp"
#include "core/byte_io.hpp"
#include "submap/cloud_store.hpp"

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
  put_submap_cloud(w, m);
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
  get_submap_cloud(in, m);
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
