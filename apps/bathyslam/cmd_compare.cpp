// bathyslam compare --survey DIR --methods LIST [--config FILE] [--set key=value ...] [--out DIR]
// Registers every overlapping submap pair with every listed method from the dead-reckoning
// guess and prints a table in the style of Table I of the MBES registration comparison.
// With --out: compare.md, compare.csv (the table) and compare_pairs.csv (every pair).
#include <iostream>
#include <optional>

#include "command.hpp"
#include "compare/method_comparison.hpp"
#include "config/config_yaml.hpp"
#include "core/atomic_file.hpp"
#include "core/output_dir.hpp"
#include "io/load_survey.hpp"
#include "pipeline/run_outputs.hpp"

namespace bathyslam_app {
namespace {

struct CompareArgs {
  std::string survey, config, out;
  std::vector<std::string> methods, set;
  bool quiet = false;
};

void write_text(const std::filesystem::path& path, const std::string& text) {
  slam::AtomicFile f(path);
  f.stream() << text;
  f.commit();
}

RegisterCommand reg(
    "compare", "Compare registration methods on every overlapping submap pair", [](CLI::App& sub) {
      auto a = std::make_shared<CompareArgs>();
      sub.add_option("--survey", a->survey, "interchange directory or vendor file(s)")->required();
      sub.add_option("--methods", a->methods, "comma-separated registration methods")
          ->required()
          ->delimiter(',');
      sub.add_option("--config", a->config, "YAML configuration (configs/*.yaml)");
      sub.add_option("--set", a->set, "override a configuration key: section.key=value");
      sub.add_option("--out", a->out, "directory for compare.md, compare.csv, compare_pairs.csv");
      sub.add_flag("--quiet", a->quiet, "print only the table");
      return [a]() {
        const slam::PipelineConfig cfg = slam::load_pipeline_config(a->config, a->set);
        slam::parse_method_names(a->methods);  // refused before any work
        std::optional<slam::OutputDir> out;  // locked; --out untouched unless the command succeeds
        if (!a->out.empty()) out.emplace(a->out);
        const slam::Survey survey = slam::load_survey(a->survey);
        const bool quiet = a->quiet;
        const slam::ComparisonResult r =
            slam::compare_methods(survey, cfg, a->methods, [quiet](const std::string& s) {
              if (!quiet) std::cerr << s << "\n";
            });
        const std::string md = slam::comparison_markdown(r);
        if (!a->out.empty()) {
          const std::filesystem::path dir = out->staging();
          write_text(dir / "compare.csv", slam::comparison_csv(r));
          write_text(dir / "compare_pairs.csv", slam::comparison_pairs_csv(r));
          write_text(dir / "compare.md", md);
          out->commit();
        }
        std::cout << md;
        if (!a->out.empty())
          std::cout << "\noutputs in " << a->out << ": compare.md compare.csv compare_pairs.csv\n";
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
