#include "config/config_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "core/error.hpp"
#include "core/text_format.hpp"
#include "registration/registration.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

// An enum with names (core/enum_names.hpp): read and written by name.
template <class T, class = void>
struct named_enum : std::false_type {};
template <class T>
struct named_enum<T, std::void_t<decltype(EnumNames<T>::list())>> : std::true_type {};

// ---- One function per struct: the list of its keys. -------------------------------
template <class V>
void fields(V& v, SubmapConfig& c) {
  v("split", c.split), v("max_pings", c.max_pings), v("max_length", c.max_length);
  v("turn_threshold", c.turn_threshold), v("max_time_gap", c.max_time_gap);
  v("min_length", c.min_length), v("min_points", c.min_points);
}
template <class V>
void fields(V& v, SpikeFilterConfig& c) {
  v("cell_size", c.cell_size), v("k_mad", c.k_mad);
  v("min_deviation", c.min_deviation), v("min_cell_points", c.min_cell_points);
}
template <class V>
void fields(V& v, BeamGateConfig& c) {
  v("sonar_flags", c.sonar_flags), v("min_range", c.min_range), v("max_range", c.max_range);
  v("max_beam_angle", c.max_beam_angle), v("min_depth", c.min_depth), v("max_depth", c.max_depth);
}
template <class V>
void fields(V& v, StatisticalOutlierConfig& c) {
  v("k", c.k), v("n_sigma", c.n_sigma), v("min_ratio", c.min_ratio);
}
template <class V>
void fields(V& v, TimeFilterConfig& c) {
  v("pings", c.pings), v("radius", c.radius), v("min_support", c.min_support);
}
template <class V>
void fields(V& v, MlsConfig& c) {
  v("radius", c.radius), v("order", c.order), v("min_neighbors", c.min_neighbors);
  v("max_neighbors", c.max_neighbors), v("max_shift", c.max_shift);
}
template <class V>
void fields(V& v, VoxelSubsampleConfig& c) {
  v("size", c.size);
}
template <class V>
void fields(V& v, UniformSubsampleConfig& c) {
  v("step", c.step);
}
template <class V>
void fields(V& v, FiltersConfig& c) {
  v("order", c.order), v.section("gates", c.gates), v.section("spike", c.spike);
  v.section("sor", c.sor);
  v.section("time", c.time), v.section("mls", c.mls), v.section("voxel", c.voxel);
  v.section("uniform", c.uniform);
}
template <class V>
void fields(V& v, OverlapConfig& c) {
  v("cell_size", c.cell_size), v("min_points_per_cell", c.min_points_per_cell);
  v("min_overlap", c.min_overlap), v("min_shared_cells", c.min_shared_cells);
  v("uncertainty_sigmas", c.uncertainty_sigmas), v("max_dilation", c.max_dilation);
  v("predicted_poses", c.predicted_poses);
}
template <class V>
void fields(V& v, CoarseConfig& c) {
  v("method", c.method), v("search_radius", c.search_radius), v("yaw_range", c.yaw_range);
  v("cell_size", c.cell_size), v("levels", c.levels), v("min_score", c.min_score);
  v("max_ambiguity", c.max_ambiguity), v("exclusion_radius", c.exclusion_radius);
  v("min_overlap", c.min_overlap), v("min_relief", c.min_relief);
  v("hypotheses", c.hypotheses), v("reject_window_edge", c.reject_window_edge);
  v("ground_window", c.ground_window), v("landmark_min_height", c.landmark_min_height);
  v("landmark_min_area", c.landmark_min_area);
  v("landmark_match_distance", c.landmark_match_distance);
  v("min_landmark_matches", c.min_landmark_matches);
  v("landmark_max_ambiguity", c.landmark_max_ambiguity);
}
template <class V>
void fields(V& v, RegistrationSettings& c) {
  v("method", c.method), v("max_correspondence_distance", c.max_correspondence_distance);
  v("max_iterations", c.max_iterations), v("translation_tolerance", c.translation_tolerance);
  v("rotation_tolerance", c.rotation_tolerance), v("num_neighbors", c.num_neighbors);
  v("voxel_size", c.voxel_size), v("four_dof", c.four_dof), v("robust_kernel", c.robust_kernel);
  v("kernel_scale", c.kernel_scale), v("trim_fraction", c.trim_fraction);
  v("surface_voxel", c.surface_voxel), v("inner_iterations", c.inner_iterations);
  v("plane_epsilon", c.plane_epsilon), v("surface_support_gate", c.surface_support_gate);
  v("surface_support_floor", c.surface_support_floor);
  v("min_points", c.min_points), v("min_correspondences", c.min_correspondences);
  v("covariance_model", c.covariance_model), v("covariance_scale", c.covariance_scale);
  v("covariance_blocks", c.covariance_blocks);
  v("degeneracy_ratio", c.degeneracy_ratio), v("degeneracy_aware", c.degeneracy_aware);
  v("degenerate_variance", c.degenerate_variance), v("min_overlap_extent", c.min_overlap_extent);
  v("ndt_resolution", c.ndt_resolution);
  v("chi2_gate", c.chi2_gate);
}
template <class V>
void fields(V& v, PointNoiseConfig& c) {
  v("attach", c.attach), v("range_sigma", c.range_sigma), v("range_sigma_rel", c.range_sigma_rel);
  v("beam_angle_sigma", c.beam_angle_sigma), v("along_sigma", c.along_sigma);
  v("attitude_sigma", c.attitude_sigma), v("xy_per_m", c.xy_per_m);
  v("xy_per_sqrt_m", c.xy_per_sqrt_m), v("yaw_sigma", c.yaw_sigma);
  v("yaw_per_sqrt_m", c.yaw_per_sqrt_m), v("depth_sigma", c.depth_sigma);
}
template <class V>
void fields(V& v, ValidationConfig& c) {
  v("min_inlier_ratio", c.min_inlier_ratio), v("max_rms_distance", c.max_rms_distance);
  v("max_translation_jump", c.max_translation_jump), v("max_rotation_jump", c.max_rotation_jump);
  v("covariance_scale", c.covariance_scale), v("min_sigma_xy", c.min_sigma_xy);
  v("min_sigma_z", c.min_sigma_z), v("min_sigma_rot", c.min_sigma_rot);
  v("basin_offset", c.basin_offset), v("basin_max_chi2", c.basin_max_chi2);
  v("basin_covariance", c.basin_covariance);
  v("loop_consistency", c.loop_consistency), v("loop_consistency_chi2", c.loop_consistency_chi2);
  v("pose_vote", c.pose_vote), v("vote_distance", c.vote_distance), v("vote_yaw", c.vote_yaw);
  v("solution_check", c.solution_check), v("check_folds", c.check_folds);
  v("check_min_gain", c.check_min_gain),
      v("single_loop_vertical_only", c.single_loop_vertical_only);
  v("check_in_sample", c.check_in_sample);
  v("inject_wrong_loops", c.inject_wrong_loops), v("inject_seed", c.inject_seed);
}
template <class V>
void fields(V& v, OdometryConfig& c) {
  v("sigma_xy_per_m", c.sigma_xy_per_m), v("sigma_xy_min", c.sigma_xy_min);
  v("sigma_z", c.sigma_z), v("sigma_z_per_hour", c.sigma_z_per_hour);
  v("sigma_yaw_per_sqrt_m", c.sigma_yaw_per_sqrt_m);
  v("sigma_roll_pitch", c.sigma_roll_pitch);
}
template <class V>
void fields(V& v, PoseGraphOptions& c) {
  v("dof", c.dof), v("loss", c.loss), v("loss_scale", c.loss_scale);
  v("max_iterations", c.max_iterations), v("function_tolerance", c.function_tolerance);
  v("deviation_prior", c.deviation_prior), v("scale_prior", c.scale_prior);
}
template <class V>
void fields(V& v, RefinementConfig& c) {
  v("enabled", c.enabled), v("knot_spacing", c.knot_spacing);
  v("outer_iterations", c.outer_iterations), v("max_iterations", c.max_iterations);
  v("points_per_pair", c.points_per_pair), v("max_correspondence", c.max_correspondence);
  v("min_correspondence", c.min_correspondence), v("normal_neighbors", c.normal_neighbors);
  v("surface_model", c.surface_model);
  v("loss", c.loss), v("loss_scale", c.loss_scale), v("surface_sigma", c.surface_sigma);
  v("velocity_noise", c.velocity_noise), v("velocity_random_walk", c.velocity_random_walk);
  v("heading_bias_walk", c.heading_bias_walk), v("depth_sigma", c.depth_sigma);
  v("depth_walk", c.depth_walk), v("scale_prior", c.scale_prior);
  v("depth_offset_prior", c.depth_offset_prior), v("deviation_prior", c.deviation_prior);
  v("fix_loss_scale", c.fix_loss_scale), v("holdout_every", c.holdout_every);
}
template <class V>
void fields(V& v, ExportConfig& c) {
  v("dem_cell_size", c.dem_cell_size), v("write_map", c.write_map);
}
template <class V>
void fields(V& v, ConsistencyConfig& c) {
  v("cell_size", c.cell_size), v("mode", c.mode);
}
template <class V>
void fields(V& v, UncertaintyConfig& c) {
  v("enabled", c.enabled), v("platform", c.platform), v("sound_speed", c.sound_speed);
  v("sound_speed_sigma", c.sound_speed_sigma);
  v("surface_sound_speed_sigma", c.surface_sound_speed_sigma);
  v("heave_sigma", c.heave_sigma), v("vertical_reference_sigma", c.vertical_reference_sigma);
  v("water_level_sigma", c.water_level_sigma), v("variance_factors", c.variance_factors);
  v("odometry_from_point_noise", c.odometry_from_point_noise);
  v("compass_deviation_sigma", c.compass_deviation_sigma);
  v("grid_outlier_gate", c.grid_outlier_gate), v("write_soundings", c.write_soundings);
  v("write_bag", c.write_bag), v("vertical_datum_epsg", c.vertical_datum_epsg);
}
template <class V>
void fields(V& v, PipelineConfig& c) {
  v("num_threads", c.num_threads), v("refine_passes", c.refine_passes);
  v.section("submaps", c.submaps), v.section("filters", c.filters);
  v.section("overlap", c.overlap), v.section("registration", c.registration);
  v.section("coarse", c.coarse), v.section("point_noise", c.point_noise);
  v.section("validation", c.validation), v.section("odometry", c.odometry);
  v.section("graph", c.graph), v.section("refinement", c.refinement);
  v.section("output", c.output);
  v.section("evaluation", c.evaluation), v.section("uncertainty", c.uncertainty);
}

// ---- Reading. ---------------------------------------------------------------------
class Reader {
 public:
  Reader(const YAML::Node& node, std::string prefix) : node_(node), prefix_(std::move(prefix)) {
    if (node_ && !node_.IsNull() && !node_.IsMap())
      throw ConfigError(prefix_.empty() ? "(top level)" : prefix_.substr(0, prefix_.size() - 1),
                        "expected a mapping");
    if (!node_ || !node_.IsMap()) return;
    std::map<std::string, int> seen;  // yaml-cpp keeps the first of duplicated keys silently
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) throw ConfigError(prefix_ + "?", "a key must be a name");
      const std::string k = kv.first.as<std::string>();
      const int line = kv.first.Mark().line + 1;
      const auto [it, fresh] = seen.emplace(k, line);
      if (!fresh)
        throw ConfigError(prefix_ + k, "given twice (lines " + std::to_string(it->second) +
                                           " and " + std::to_string(line) + ")");
    }
  }
  template <class T>
  void operator()(const char* key, T& value) {
    known_.insert(key);
    if (!node_ || !node_[key]) return;
    if constexpr (named_enum<T>::value) {
      // Enums parsed here, at the edge: the error lists the allowed names.
      const YAML::Node& n = node_[key];
      const std::string name = n.IsScalar() ? n.as<std::string>() : YAML::Dump(n);
      if (!n.IsScalar() || !parse_enum(name, &value))
        throw ConfigError(prefix_ + key, "unknown value '" + echo(name) +
                                             "' (allowed: " + enum_choices<T>() + ")");
    } else {
      try {
        convert(node_[key], value);
      } catch (const YAML::Exception&) {
        throw ConfigError(prefix_ + key, "bad value '" + echo(YAML::Dump(node_[key])) + "'");
      }
      check_number(prefix_ + key, value);
    }
  }
  template <class S>
  void section(const char* key, S& s) {
    known_.insert(key);
    Reader sub(node_ ? node_[key] : YAML::Node(), prefix_ + key + ".");
    fields(sub, s);
    sub.finish();
  }
  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!known_.count(k)) throw ConfigError(prefix_ + k, "unknown key");
    }
  }

 private:
  // Every number is finite and every count non-negative (ranges per key: validate_ranges()).
  static void check_number(const std::string& key, double v) {
    if (!std::isfinite(v)) throw ConfigError(key, "must be a finite number");
  }
  static void check_number(const std::string& key, int v) {
    if (v < 0) throw ConfigError(key, "must not be negative");
  }
  template <class T>
  static void check_number(const std::string&, const T&) {}
  template <class T>
  static void convert(const YAML::Node& n, T& v) {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a scalar");
    v = n.as<T>();
  }
  static void convert(const YAML::Node& n, std::vector<std::string>& v) {
    if (!n.IsSequence()) throw YAML::Exception(YAML::Mark(), "not a list");
    v.clear();
    for (const auto& e : n) {
      if (!e.IsScalar()) throw YAML::Exception(YAML::Mark(), "not a list of names");
      v.push_back(e.as<std::string>());
    }
  }
  static void convert(const YAML::Node& n, PoseGraphOptions::Dof& v) {
    const int d = n.as<int>();
    if (d != 4 && d != 6) throw YAML::Exception(YAML::Mark(), "dof must be 4 or 6");
    v = d == 4 ? PoseGraphOptions::Dof::kFour : PoseGraphOptions::Dof::kSix;
  }
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> known_;
};

// ---- Writing. ---------------------------------------------------------------------
class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, T& value) {
    if constexpr (named_enum<T>::value)
      out_ << YAML::Key << key << YAML::Value << enum_name(value);
    else
      out_ << YAML::Key << key << YAML::Value << value;
  }
  void operator()(const char* key, std::vector<std::string>& list) {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << list;
  }
  void operator()(const char* key, PoseGraphOptions::Dof& d) {
    out_ << YAML::Key << key << YAML::Value << (d == PoseGraphOptions::Dof::kFour ? 4 : 6);
  }
  template <class S>
  void section(const char* key, S& s) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    fields(*this, s);
    out_ << YAML::EndMap;
  }

 private:
  YAML::Emitter& out_;
};

/// Every enum is parsed by the Reader; what remains is whether the build has the method.
void validate_choices(const PipelineConfig& c) {
  if (registration_method_available(c.registration.method)) return;
  std::string list;
  for (const std::string& a : registration_methods()) list += (list.empty() ? "" : ", ") + a;
  throw ConfigError("registration.method", std::string("'") + enum_name(c.registration.method) +
                                               "' needs a build with BATHYSLAM_WITH_PCL=ON "
                                               "(allowed in this build: " +
                                               list + ")");
}

void at_least(const char* key, double v, double min) {
  if (!(v >= min))
    throw ConfigError(key, "must be at least " + fixed(min, min == std::floor(min) ? 0 : 3));
}
void positive(const char* key, double v) {
  if (!(v > 0)) throw ConfigError(key, "must be positive");
}

/// Counts that must be positive and sizes that must be > 0 (finiteness and non-negative
/// integers are checked for every key as it is read).
void validate_ranges(const PipelineConfig& c) {
  at_least("submaps.max_pings", c.submaps.max_pings, 1);
  positive("submaps.max_length", c.submaps.max_length);
  positive("submaps.turn_threshold", c.submaps.turn_threshold);
  positive("submaps.max_time_gap", c.submaps.max_time_gap);
  positive("filters.spike.cell_size", c.filters.spike.cell_size);
  positive("filters.spike.k_mad", c.filters.spike.k_mad);
  const RegistrationSettings& r = c.registration;
  at_least("registration.max_iterations", r.max_iterations, 1);
  at_least("registration.inner_iterations", r.inner_iterations, 1);
  at_least("registration.covariance_blocks", r.covariance_blocks, 0);
  at_least("registration.num_neighbors", r.num_neighbors, 3);
  at_least("registration.voxel_size", r.voxel_size, 0);
  positive("registration.kernel_scale", r.kernel_scale);
  positive("registration.trim_fraction", r.trim_fraction);
  if (r.trim_fraction > 1) throw ConfigError("registration.trim_fraction", "must be at most 1");
  positive("registration.ndt_resolution", r.ndt_resolution);
  positive("registration.covariance_scale", r.covariance_scale);
  at_least("graph.max_iterations", c.graph.max_iterations, 1);
  positive("graph.loss_scale", c.graph.loss_scale);
  positive("graph.function_tolerance", c.graph.function_tolerance);
  at_least("graph.deviation_prior", c.graph.deviation_prior, 0);
  at_least("graph.scale_prior", c.graph.scale_prior, 0);
  positive("validation.covariance_scale", c.validation.covariance_scale);
  const RefinementConfig& f = c.refinement;
  positive("refinement.knot_spacing", f.knot_spacing);
  at_least("refinement.outer_iterations", f.outer_iterations, 1);
  at_least("refinement.max_iterations", f.max_iterations, 1);
  at_least("refinement.points_per_pair", f.points_per_pair, 1);
  positive("refinement.max_correspondence", f.max_correspondence);
  positive("refinement.min_correspondence", f.min_correspondence);
  if (f.min_correspondence > f.max_correspondence)
    throw ConfigError("refinement.min_correspondence",
                      "must not exceed refinement.max_correspondence");
  at_least("refinement.normal_neighbors", f.normal_neighbors, 5);
  positive("refinement.loss_scale", f.loss_scale);
  positive("refinement.surface_sigma", f.surface_sigma);
  positive("refinement.velocity_noise", f.velocity_noise);
  positive("refinement.velocity_random_walk", f.velocity_random_walk);
  positive("refinement.heading_bias_walk", f.heading_bias_walk);
  positive("refinement.depth_sigma", f.depth_sigma);
  positive("refinement.depth_walk", f.depth_walk);
  positive("refinement.scale_prior", f.scale_prior);
  positive("refinement.depth_offset_prior", f.depth_offset_prior);
  positive("refinement.deviation_prior", f.deviation_prior);
  positive("refinement.fix_loss_scale", f.fix_loss_scale);
  at_least("refinement.holdout_every", f.holdout_every, 0);
  if (f.holdout_every == 1)
    throw ConfigError("refinement.holdout_every",
                      "must be 0 (no acceptance test) or at least 2 (1 holds out every pair)");
  if (c.validation.inject_wrong_loops > 1)
    throw ConfigError("validation.inject_wrong_loops", "must be a fraction 0 to 1");
}

}  // namespace

namespace {

// The YAML document of `file` (an empty mapping for no file), errors naming the file/line.
YAML::Node read_yaml(const std::filesystem::path& file) {
  YAML::Node root;
  if (!file.empty()) {
    std::error_code ec;
    if (fs::is_directory(file, ec))
      throw InputError::in_file(file.string(), "is a directory, not a configuration file");
    if (!fs::exists(file, ec))
      throw InputError::in_file(file.string(), "no such configuration file");
    try {
      root = YAML::LoadFile(file.string());
    } catch (const YAML::BadFile&) {
      throw InputError::in_file(file.string(), "cannot read configuration file");
    } catch (const YAML::Exception& e) {
      throw InputError::at_line(file.string(), e.mark.line + 1, e.msg);
    } catch (const std::exception& e) {  // e.g. basic_filebuf::underflow on an unreadable file
      throw InputError::in_file(file.string(),
                                std::string("cannot read configuration file: ") + e.what());
    }
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  return root;
}

// --set key=value overrides written into the document before it is read.
void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(o, "--set expects key=value (e.g. registration.method=icp)");
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    if (o.find_first_of("\n\r") != std::string::npos)
      throw ConfigError(echo(key), "--set value must be one line (it contains a newline)");
    std::vector<std::string> parts;
    std::stringstream ss(key);
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
    // Node::reset re-seats the handle; operator= would overwrite the node's value.
    YAML::Node n;
    n.reset(root);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!n[parts[i]]) n[parts[i]] = YAML::Node(YAML::NodeType::Map);
      YAML::Node child = n[parts[i]];
      n.reset(child);
      if (!n.IsMap()) throw ConfigError(key, "'" + parts[i] + "' is not a section");
    }
    YAML::Node parsed;
    try {
      parsed = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw ConfigError(key, "--set value '" + echo(value) + "' is not valid YAML: " + e.msg);
    }
    if (!parsed.IsScalar() && !parsed.IsSequence() && !parsed.IsNull())
      throw ConfigError(key, "--set value '" + echo(value) + "' must be a scalar or a [list]");
    n[parts.back()] = parsed;
  }
}

// Checks of single values and pairs of values the range table does not express.
void validate_settings(const PipelineConfig& config) {
  if (config.refine_passes < 0 || config.refine_passes > 10)
    throw ConfigError("refine_passes", "must be 0 to 10");
  if (config.registration.max_correspondence_distance <= 0)
    throw ConfigError("registration.max_correspondence_distance", "must be positive");
  if (config.overlap.cell_size <= 0) throw ConfigError("overlap.cell_size", "must be positive");
  validate(config.evaluation, "evaluation.");
  if (config.output.dem_cell_size <= 0)
    throw ConfigError("output.dem_cell_size", "must be positive");
  validate(config.filters);
  validate(config.point_noise);
  validate(config.uncertainty);
  if (config.coarse.cell_size <= 0) throw ConfigError("coarse.cell_size", "must be positive");
  if (config.validation.vote_distance <= 0)
    throw ConfigError("validation.vote_distance", "must be positive");
  if (config.validation.vote_yaw <= 0) throw ConfigError("validation.vote_yaw", "must be positive");
  if (config.validation.check_folds < 2 || config.validation.check_folds > 20)
    throw ConfigError("validation.check_folds", "must be 2 to 20");
  if (!(config.validation.check_min_gain >= 0 && config.validation.check_min_gain < 1))
    throw ConfigError("validation.check_min_gain", "must be at least 0 and below 1");
  if (config.coarse.levels < 1 || config.coarse.levels > 8)
    throw ConfigError("coarse.levels", "must be 1 to 8");
  if (config.coarse.min_landmark_matches < 2)
    throw ConfigError("coarse.min_landmark_matches", "must be at least 2");
  if (config.overlap.uncertainty_sigmas < 0)
    throw ConfigError("overlap.uncertainty_sigmas", "must not be negative");
}

}  // namespace

PipelineConfig load_pipeline_config(const std::filesystem::path& file,
                                    const std::vector<std::string>& overrides) {
  YAML::Node root = read_yaml(file);
  if (root.IsMap() && root["spike_filter"])
    throw ConfigError("spike_filter",
                      "moved to filters.spike (the same keys; the stage is on "
                      "when 'spike' is in filters.order, 'enabled' is gone)");
  apply_overrides(root, overrides);
  PipelineConfig config;
  Reader r(root, "");
  fields(r, config);
  r.finish();
  if (config.num_threads < 1 || config.num_threads > kMaxThreads)
    throw ConfigError("num_threads", "must be 1 to " + std::to_string(kMaxThreads) + ", got " +
                                         std::to_string(config.num_threads));
  validate_choices(config);
  validate_ranges(config);
  validate_settings(config);
  return config;
}

namespace {

class KeyLister {
 public:
  explicit KeyLister(std::vector<std::string>& keys, std::string prefix = {})
      : keys_(keys), prefix_(std::move(prefix)) {}
  template <class T>
  void operator()(const char* key, T&) {
    keys_.push_back(prefix_ + key);
  }
  template <class S>
  void section(const char* key, S& s) {
    KeyLister sub(keys_, prefix_ + key + ".");
    fields(sub, s);
  }

 private:
  std::vector<std::string>& keys_;
  std::string prefix_;
};

}  // namespace

std::vector<std::string> pipeline_config_keys() {
  std::vector<std::string> keys;
  PipelineConfig c;
  KeyLister lister(keys);
  fields(lister, c);
  return keys;
}

std::string pipeline_config_yaml(const PipelineConfig& config) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  PipelineConfig copy = config;
  Writer w(out);
  fields(w, copy);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace slam
