#include "staged/shard_file.hpp"

#include "core/atomic_file.hpp"

namespace slam {
namespace {

constexpr char kMagic[9] = "BSSHARD1";
constexpr std::uint32_t kVersion = 1;

template <typename M>
void put_matrix(ByteWriter& w, const M& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) w.put<double>(m.data()[i]);
}
template <typename M>
void get_matrix(ByteCursor& in, M& m, const char* what) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = in.get<double>(what);
}
// An enum stored as int32, checked against its last value.
template <typename E>
E get_enum(ByteCursor& in, E last, const char* what) {
  const std::size_t at = in.position();
  const auto v = in.get<std::int32_t>(what);
  if (v < 0 || v > static_cast<std::int32_t>(last))
    in.fail_at(at, std::string(what) + " " + std::to_string(v) + " is out of range");
  return static_cast<E>(v);
}

void put_registration(ByteWriter& w, const RegistrationResult& r) {
  put_pose(w, r.T_target_source);
  w.put_bool(r.converged);
  w.put<std::int32_t>(static_cast<std::int32_t>(r.status));
  w.put<std::int32_t>(r.iterations);
  w.put<std::uint64_t>(r.num_inliers);
  w.put<double>(r.inlier_ratio);
  w.put<double>(r.final_error);
  w.put<double>(r.rms_distance);
  put_matrix(w, r.H);
  put_matrix(w, r.covariance);
  w.put<std::uint64_t>(r.degenerate_directions.size());
  for (const Vector6d& d : r.degenerate_directions) put_matrix(w, d);
  w.put<double>(r.overlap_length);
  w.put<double>(r.overlap_width);
  put_matrix(w, r.overlap_short_axis);
  w.put_bool(r.strip_degenerate);
  w.put_bool(r.roll_pitch_held);
  w.put_text(r.failure);
  w.put<double>(r.residual_variance);
  w.put<std::uint64_t>(r.source_points);
  w.put<std::uint64_t>(r.target_points);
}

RegistrationResult get_registration(ByteCursor& in) {
  RegistrationResult r;
  r.T_target_source = get_pose(in, "registered pose");
  r.converged = in.get_bool("converged flag");
  r.status = get_enum(in, RegistrationStatus::kUnavailable, "registration status");
  r.iterations = in.get<std::int32_t>("iterations");
  r.num_inliers = in.get<std::uint64_t>("inliers");
  r.inlier_ratio = in.get<double>("inlier ratio");
  r.final_error = in.get<double>("final error");
  r.rms_distance = in.get<double>("rms distance");
  get_matrix(in, r.H, "Hessian");
  get_matrix(in, r.covariance, "covariance");
  r.degenerate_directions.resize(in.get_count("degenerate direction count", 48));
  for (Vector6d& d : r.degenerate_directions) get_matrix(in, d, "degenerate direction");
  r.overlap_length = in.get<double>("overlap length");
  r.overlap_width = in.get<double>("overlap width");
  get_matrix(in, r.overlap_short_axis, "overlap short axis");
  r.strip_degenerate = in.get_bool("strip flag");
  r.roll_pitch_held = in.get_bool("roll-pitch flag");
  r.failure = in.get_text("failure text");
  r.residual_variance = in.get<double>("residual variance");
  r.source_points = in.get<std::uint64_t>("source points");
  r.target_points = in.get<std::uint64_t>("target points");
  return r;
}

void put_coarse(ByteWriter& w, const CoarseResult& c) {
  put_pose(w, c.T_target_source);
  w.put_bool(c.success);
  w.put<std::int32_t>(static_cast<std::int32_t>(c.method));
  w.put_text(c.failure);
  w.put<double>(c.score);
  w.put<double>(c.second_score);
  w.put<double>(c.ambiguity);
  w.put<double>(c.overlap);
  w.put<std::int32_t>(c.landmarks_target);
  w.put<std::int32_t>(c.landmarks_source);
  w.put<double>(c.shift);
  w.put<double>(c.yaw);
}

CoarseResult get_coarse(ByteCursor& in) {
  CoarseResult c;
  c.T_target_source = get_pose(in, "coarse pose");
  c.success = in.get_bool("coarse success flag");
  c.method = get_enum(in, CoarseMethod::kAuto, "coarse method");
  c.failure = in.get_text("coarse failure text");
  c.score = in.get<double>("coarse score");
  c.second_score = in.get<double>("coarse second score");
  c.ambiguity = in.get<double>("coarse ambiguity");
  c.overlap = in.get<double>("coarse overlap");
  c.landmarks_target = in.get<std::int32_t>("target landmarks");
  c.landmarks_source = in.get<std::int32_t>("source landmarks");
  c.shift = in.get<double>("coarse shift");
  c.yaw = in.get<double>("coarse yaw");
  return c;
}

}  // namespace

void put_pair_report(ByteWriter& w, const PairReport& p) {
  RegistrationRequest pair_only;
  pair_only.pair = p.pair;
  put_request(w, pair_only);  // the pair (its start and overlap are the request's)
  put_registration(w, p.registration);
  put_pose(w, p.T_target_source_init);
  put_coarse(w, p.coarse);
  put_pose(w, p.T_target_source_start);
  w.put_bool(p.accepted);
  w.put<std::int32_t>(static_cast<std::int32_t>(p.outcome));
  w.put_text(p.verdict);
  w.put_bool(p.beyond_jump_only);
  w.put<double>(p.chi2_after);
  w.put<double>(p.truth_translation_error);
  w.put<double>(p.truth_rotation_error);
  w.put<double>(p.truth_nees);
}

PairReport get_pair_report(ByteCursor& in) {
  PairReport p;
  p.pair = get_request(in).pair;
  p.registration = get_registration(in);
  p.T_target_source_init = get_pose(in, "initial pose");
  p.coarse = get_coarse(in);
  p.T_target_source_start = get_pose(in, "start pose");
  p.accepted = in.get_bool("accepted flag");
  p.outcome = get_enum(in, Verdict::kGraphInconsistent, "verdict");
  p.verdict = in.get_text("verdict text");
  p.beyond_jump_only = in.get_bool("beyond-jump flag");
  p.chi2_after = in.get<double>("chi2");
  p.truth_translation_error = in.get<double>("truth translation error");
  p.truth_rotation_error = in.get<double>("truth rotation error");
  p.truth_nees = in.get<double>("truth NEES");
  return p;
}

void write_shard_file(const std::filesystem::path& file, const ShardFile& s) {
  ByteWriter w;
  w.put_raw(std::string(kMagic, 8));
  w.put<std::uint32_t>(kVersion);
  w.put<std::uint64_t>(s.plan_id);
  w.put<std::int32_t>(s.round);
  w.put<std::int32_t>(s.shard);
  w.put<std::int32_t>(s.shards);
  w.put<std::uint64_t>(s.requests);
  w.put<std::uint64_t>(s.results.size());
  for (const ShardResult& r : s.results) {
    w.put<std::uint64_t>(r.index);
    put_request(w, r.request);
    put_pair_report(w, r.report);
  }
  w.put_checksum();
  AtomicFile f(file, true);
  f.stream().write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
  f.commit();
}

ShardFile read_shard_file(const std::filesystem::path& file) {
  ByteCursor in(file);
  in.expect_header(kMagic, kVersion, "bathyslam shard file");
  ShardFile s;
  s.plan_id = in.get<std::uint64_t>("plan id");
  s.round = in.get<std::int32_t>("round");
  s.shard = in.get<std::int32_t>("shard");
  s.shards = in.get<std::int32_t>("shard count");
  s.requests = in.get<std::uint64_t>("request count");
  if (s.shards < 1 || s.shard < 0 || s.shard >= s.shards)
    in.fail_at(24, "shard " + std::to_string(s.shard) + " of " + std::to_string(s.shards));
  s.results.resize(in.get_count("result count", 8));
  for (ShardResult& r : s.results) {
    const std::size_t at = in.position();
    r.index = in.get<std::uint64_t>("request index");
    if (r.index >= s.requests || !in_shard(r.index, s.shard, s.shards))
      in.fail_at(at, "request " + std::to_string(r.index) + " does not belong to shard " +
                         std::to_string(s.shard) + "/" + std::to_string(s.shards));
    r.request = get_request(in);
    r.report = get_pair_report(in);
  }
  in.expect_end();
  return s;
}

}  // namespace slam
