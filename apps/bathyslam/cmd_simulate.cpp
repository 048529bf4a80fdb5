// bathyslam simulate --scene pockmarks|pipeline|random|dem:FILE --out DIR [--seed N] [--scale
// small|full]
//                    [--drift F] [--bias F] [--noise default|noisy] [--fixes none|usbl]
//                    [--lines N --line-length L] [--format csv|bin]
#include <chrono>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "core/error.hpp"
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
      auto format = std::make_shared<std::string>("csv");
      sub.add_option("--lines", cfg->lines,
                     "a long survey: this many parallel lines (with --line-length; blocks of 8 "
                     "with cross lines every 480 m; pockmarks and pipeline scenes)")
          ->check(CLI::Range(1, 1000000));
      sub.add_option("--line-length", cfg->line_length, "[m] length of each --lines line")
          ->check(CLI::Range(50.0, 1e6));
      sub.add_option("--format", *format,
                     "how the pings are written: csv (pings.csv) | bin (pings.bin, compact "
                     "binary, docs/formats.md)")
          ->check(CLI::IsMember({"csv", "bin"}));
      return [cfg, out, format]() {
        const auto t0 = std::chrono::steady_clock::now();
        // A DEM is named by its absolute path: sim.yaml must rebuild the seabed from anywhere.
        if (cfg->scene.rfind("dem:", 0) == 0)
          cfg->scene =
              "dem:" + std::filesystem::absolute(cfg->scene.substr(4)).lexically_normal().string();
        if ((cfg->lines > 0) != (cfg->line_length > 0))
          throw slam::InputError("--lines and --line-length go together");
        slam::PingsFormat f = slam::PingsFormat::kCsv;
        slam::parse_enum(*format, &f);
        slam::OutputDir dir(*out);  // locked; --out untouched unless the command succeeds
        // Streamed: each ping is written as it is made (a long survey is never held).
        const slam::SimulationSummary sim = slam::simulate_to_dir(*cfg, dir.staging(), f);
        for (const std::string& name : slam::survey_dir_files())
          dir.remove_on_commit(name);  // no stale file
        dir.commit();
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::cout << "simulated " << cfg->scene << " (" << cfg->scale << ", seed " << cfg->seed
                  << "): " << sim.pings << " pings, " << sim.soundings << " soundings, "
                  << sim.nav_samples << " nav samples, max DR drift " << sim.max_drift << " m, in "
                  << s << " s -> " << *out << "\n";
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
