#pragma once
// Simulated surveys shared by the tests of one binary: each (scene, scale, seed) is simulated
// once per process and kept, so several tests can score the same survey without paying for it
// again.
#include <map>
#include <string>
#include <tuple>

#include "sim/simulator.hpp"

namespace slam_test {

inline const slam::SimulatedSurvey& cached_survey(const std::string& scene, int seed,
                                                  const std::string& scale = "small") {
  static std::map<std::tuple<std::string, std::string, int>, slam::SimulatedSurvey> cache;
  const auto key = std::make_tuple(scene, scale, seed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    slam::SimulationConfig sc;
    sc.scene = scene;
    sc.scale = scale;
    sc.seed = seed;
    it = cache.emplace(key, slam::simulate(sc)).first;
  }
  return it->second;
}

/// A three-sample nav.csv and a three-beam pings.csv of the interchange format (docs/formats.md):
/// the smallest valid survey, for the readers' and the CLI's error paths.
inline const char* const kTinyNav =
    "time,x,y,depth,heading\n"
    "100.0,0,0,40,90\n"
    "101.0,1.5,0,40,90\n"
    "102.0,3.0,0,40,90\n";
inline const char* const kTinyPings =
    "ping,time,beam,along,across,depth,flag\n"
    "1,100.5,0,0,-10,20,0\n"
    "1,100.5,1,0,10,20,0\n"
    "2,101.5,0,0,-10,21,1\n";

}  // namespace slam_test
