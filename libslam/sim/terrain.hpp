#pragma once
// Analytic seabed models for the simulator: a base plane (or a real gridded seabed, see
// sim/dem_grid.hpp) plus pockmarks (smooth bowls), boulders (ellipsoid caps), Gaussian
// hills and outcrops, trenches, pipelines (half-buried cylinders) and periodic bedforms
// (roughness, megaripples and sand waves, with an asymmetric profile). Heights are z-up
// [m] (seabed at z = -water depth).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace slam {

class DemGrid;

struct Pockmark {
  double x, y, radius, depth;
};  ///< [m]
struct Boulder {
  double x, y, radius, height;
};  ///< [m] ellipsoid cap on the seabed
struct Hill {
  double x, y, sigma, height;
};  ///< [m] Gaussian bump
struct Pipeline {
  double x0, y0, x1, y1, radius;
};  ///< [m] cylinder lying on the seabed
/// A straight trench with a Gaussian cross-section: depth at the axis, 1-sigma half width.
struct Trench {
  double x0, y0, x1, y1, half_width, depth;
};  ///< [m]
/// A periodic bedform of phase k·x + phase. With asymmetry a the profile is
/// amplitude · (sin φ + a/2 · sin 2φ): a steeper lee face, as sand waves have (a in [0, 1]).
struct Ripple {
  double kx, ky, phase, amplitude;  ///< [rad/m], [rad], [m]
  double asymmetry = 0;             ///< [-]
};

class Terrain {
 public:
  double base_height = -60;            ///< [m] at (0, 0); added to the DEM when there is one
  double slope_x = 0, slope_y = 0;     ///< [m/m]
  std::shared_ptr<const DemGrid> dem;  ///< real gridded seabed (heights z-up), or none
  std::vector<Pockmark> pockmarks;
  std::vector<Boulder> boulders;
  std::vector<Hill> hills;
  std::vector<Pipeline> pipelines;
  std::vector<Trench> trenches;
  std::vector<Ripple> ripples;

  /// Seabed height at (x, y) [m]; call index() after editing the feature lists.
  double height(double x, double y) const;
  void index();

  /// The scene of `bathyslam simulate --scene NAME`, reproducible per seed: pockmarks,
  /// pipeline, random (sim/random_scene.hpp) or dem:FILE.
  static Terrain scene(const std::string& name, std::uint64_t seed);

 private:
  // Bucket grid over discs (centre, radius): which discs may contain a point.
  struct DiscIndex {
    double cell = 40, x0 = 0, y0 = 0;  ///< [m]
    int nx = 0, ny = 0;
    std::vector<std::vector<int>> buckets;
    template <class Disc>
    void build(const std::vector<Disc>& discs);
    const std::vector<int>* at(double x, double y) const;
  };
  DiscIndex pockmark_index_, boulder_index_;
};

}  // namespace slam
