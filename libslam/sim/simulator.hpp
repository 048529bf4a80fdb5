#pragma once
// `bathyslam simulate`: a complete survey with known truth over an analytic seabed.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/survey.hpp"
#include "io/survey_csv.hpp"
#include "sim/dead_reckoning.hpp"
#include "sim/mbes_model.hpp"
#include "sim/terrain.hpp"
#include "sim/trajectory.hpp"

namespace slam {

struct SimulationConfig {
  /// pockmarks | pipeline | random (everything drawn from the seed, sim/random_scene.hpp) |
  /// dem:FILE (a real gridded seabed, the rest drawn as for random)
  std::string scene = "pockmarks";
  std::string scale = "small";  ///< small (ctest) | full (benchmark size)
  std::uint64_t seed = 1;
  double drift_factor = 1.0;  ///< multiplies every dead-reckoning error (issue: large drift)
  /// Multiplies only the systematic heading errors (initial compass bias and the
  /// heading-dependent deviation): drift of tens of metres that moves each survey line
  /// nearly rigidly, while the random errors that bend a submap stay as they are.
  double bias_factor = 1.0;
  /// default | noisy: 10x the spikes (3 % of beams) plus 2 % water-column clutter
  std::string noise = "default";
  /// none | usbl: absolute fixes in fixes.csv (sim/usbl_fixes.hpp): every 5 s, 1 % of the
  /// slant range from a ship near the AUV, 5 % outliers, three gaps
  std::string fixes = "none";
  /// > 0: a long survey instead of the scene's own pattern (pockmarks and pipeline scenes):
  /// `lines` parallel lines of `line_length` along x, in blocks of 8 with cross lines every
  /// 480 m across each block; the seabed's features are spread over the whole area at the
  /// scene's density. The scale still sets the sonar (beams, ping rate).
  int lines = 0;
  double line_length = 0;  ///< [m] with lines > 0
};

struct SimulatedSurvey {
  Survey survey;  ///< nav = dead reckoning, nav_truth = truth
  Terrain terrain;
  std::vector<std::vector<char>> spike_truth;  ///< per ping, per beam: 1 spike, 2 clutter, 0 seabed
  TrajectoryConfig trajectory;
  MbesConfig mbes;
  DeadReckoningConfig dead_reckoning;
  double ping_rate = 1;  ///< [Hz]
  /// What a random or dem scene drew (written to sim.yaml under `drawn:`); empty otherwise.
  std::vector<std::pair<std::string, std::string>> drawn;
  std::size_t fix_outliers = 0;  ///< fixes.csv rows made outliers (--fixes usbl)
};

SimulatedSurvey simulate(const SimulationConfig& config);

/// The seabed of a simulation (the scene, spread over the long survey's area if any).
Terrain simulated_terrain(const SimulationConfig& config);

struct SimulationSummary {
  std::size_t pings = 0, soundings = 0, nav_samples = 0;
  double max_drift = 0;  ///< [m] largest horizontal DR - truth distance
  std::vector<std::pair<std::string, std::string>> drawn;  ///< as SimulatedSurvey::drawn
};

/// simulate() + write_simulation() without holding the pings: each ping is written (and its
/// spike labels) as it is made, so memory does not grow with the soundings. Same files as
/// write_simulation(simulate(config)) for the same format.
SimulationSummary simulate_to_dir(const SimulationConfig& config, const std::filesystem::path& dir,
                                  PingsFormat format = PingsFormat::kCsv);

/// Writes the interchange directory plus sim.yaml (scene, scale, seed: enough to
/// rebuild the true seabed for evaluation) and spikes.csv (labels of injected spikes).
void write_simulation(const SimulatedSurvey& sim, const SimulationConfig& config,
                      const std::filesystem::path& dir);

/// Reads sim.yaml of a simulated survey directory; false if the file is absent.
bool read_simulation_config(const std::filesystem::path& dir, SimulationConfig& config);

/// The dead-reckoning error model a simulated survey directory was made with (rebuilt from
/// its sim.yaml); false for any other survey.
bool simulated_dead_reckoning(const std::filesystem::path& dir, DeadReckoningConfig& config);

/// The true seabed height h(x, y) of a simulated survey directory (rebuilt from its
/// sim.yaml), or an empty function for any other survey.
std::function<double(double, double)> simulated_seabed(const std::filesystem::path& dir);

}  // namespace slam
