// bathyslam simulate --scene pockmarks|pipeline|random|dem:FILE --out DIR [--seed N] [--scale
// small|full]
//                    [--drift F] [--bias F] [--noise default|noisy] [--fixes none|usbl]
#include <chrono>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "core/output_dir.hpp"
#include "io/survey_csv.hpp"
#include "sim/simulator.hpp"

namespace bathyslam_app {
namespace {

RegisterCommand reg(
    "simulate", "Simulate a survey with known truth (interchange directory)", [](CLI::App& sub) {
      auto cfg = std::make_shared<slam::SimulationConfig>();
      auto out = std::make_shared<std::string>();
      sub.add_option(
             "--scene", cfg->scene,
             "pockmarks | pipeline | random (seabed, sonar, platform, pattern and DR errors "
             "drawn from the seed; docs/simulator.md) | dem:FILE (a real seabed grid)")
          ->check([](const std::string& v) {
            if (v == "pockmarks" || v == "pipeline" || v == "random") return std::string();
            if (v.rfind("dem:", 0) == 0 && v.size() > 4) return std::string();
            return "unknown scene '" + v + "' (expected pockmarks, pipeline, random or dem:FILE)";
          });
      sub.add_option("--out", *out, "output survey directory")->required();
      sub.add_option("--seed", cfg->seed, "random seed (same seed, same survey)");
      sub.add_option("--scale", cfg->scale, "small (tests) | full (benchmark)")
          ->check(CLI::IsMember({"small", "full"}));
      sub.add_option("--drift", cfg->drift_factor, "multiply every dead-reckoning error by this");
      sub.add_option(
          "--bias", cfg->bias_factor,
          "multiply only the systematic heading errors (compass bias, deviation) by this");
      sub.add_option("--noise", cfg->noise,
                     "default | noisy (3 % spikes, 2 % water-column clutter)")
          ->check(CLI::IsMember({"default", "noisy"}));
      sub.add_option("--fixes", cfg->fixes,
                     "none | usbl (fixes.csv: USBL fixes every 5 s, 1 % of slant range, 5 % "
                     "outliers, gaps)")
          ->check(CLI::IsMember({"none", "usbl"}));
      return [cfg, out]() {
        const auto t0 = std::chrono::steady_clock::now();
        // A DEM is named by its absolute path: sim.yaml must rebuild the seabed from anywhere.
        if (cfg->scene.rfind("dem:", 0) == 0)
          cfg->scene =
              "dem:" + std::filesystem::absolute(cfg->scene.substr(4)).lexically_normal().string();
        slam::OutputDir dir(*out);  // locked; --out untouched unless the command succeeds
        const slam::SimulatedSurvey sim = slam::simulate(*cfg);
        slam::write_simulation(sim, *cfg, dir.staging());
        for (const std::string& f : slam::survey_dir_files())
          dir.remove_on_commit(f);  // no stale file
        dir.commit();
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double drift = 0;
        for (std::size_t i = 0; i < sim.survey.nav.size(); ++i)
          drift = std::max(drift, std::hypot(sim.survey.nav[i].x - (*sim.survey.nav_truth)[i].x,
                                             sim.survey.nav[i].y - (*sim.survey.nav_truth)[i].y));
        std::cout << "simulated " << cfg->scene << " (" << cfg->scale << ", seed " << cfg->seed
                  << "): " << sim.survey.pings.size() << " pings, "
                  << sim.survey.sounding_count(false) << " soundings, " << sim.survey.nav.size()
                  << " nav samples, max DR drift " << drift << " m, in " << s << " s -> " << *out
                  << "\n";
        if (!sim.drawn.empty()) {
          std::cout << "drawn:";
          for (const auto& [key, value] : sim.drawn) std::cout << " " << key << "=" << value;
          std::cout << "\n";
        }
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
