#pragma once
// Surveys nobody tuned for: `bathyslam simulate --scene random --seed N` draws the seabed,
// the sonar, the platform, the survey pattern and the dead-reckoning errors from the
// realistic ranges documented in docs/simulator.md; `--scene dem:FILE` does the same over
// a real gridded seabed (sim/dem_grid.hpp). Everything drawn is listed in `facts` and
// written into sim.yaml. The draw depends only on the scene name and the seed.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/dead_reckoning.hpp"
#include "sim/mbes_model.hpp"
#include "sim/terrain.hpp"
#include "sim/trajectory.hpp"

namespace slam {

struct SceneDraw {
  Terrain terrain;
  TrajectoryConfig trajectory;
  MbesConfig mbes;
  DeadReckoningConfig dead_reckoning;
  double ping_rate = 1;    ///< [Hz]
  std::string platform;    ///< auv | ship
  std::string seabed;      ///< the seabed class drawn (mud, sand-waves, rough, ...)
  double water_depth = 0;  ///< [m] nominal, at the survey centre
  double swath_width = 0;  ///< [m] nominal, over a flat seabed
  /// Every drawn value as (key, value) in drawing order, for sim.yaml.
  std::vector<std::pair<std::string, std::string>> facts;
};

bool is_dem_scene(const std::string& scene);  ///< "dem:FILE"

/// The draw of `scene` ("random" or "dem:FILE") for `seed`. Throws InputError for an
/// unreadable DEM file.
SceneDraw draw_scene(const std::string& scene, std::uint64_t seed);

/// Lowers the ping rate of a drawn survey so that it has at most `max_soundings`
/// soundings over its survey lines (the benchmark's budget); returns the factor applied.
double limit_soundings(SceneDraw& draw, double max_soundings);

}  // namespace slam
