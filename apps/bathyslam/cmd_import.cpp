// bathyslam import FILE... --out DIR: Kongsberg .all/.kmall, GSF or XTF files -> one interchange
// survey directory (nav.csv, pings.csv or --format bin pings.bin, survey.yaml), georeferenced in
// one UTM zone.
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "core/error.hpp"
#include "core/output_dir.hpp"
#include "io/survey_csv.hpp"
#include "io/vendor.hpp"

namespace bathyslam_app {
namespace {
namespace fs = std::filesystem;

/// Files as given; a directory stands for the vendor files directly inside it.
std::vector<fs::path> expand(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const std::string& a : args) {
    if (!fs::is_directory(a)) {
      out.emplace_back(a);
      continue;
    }
    const std::vector<fs::path> in_dir = slam::vendor_files_in(a);
    if (in_dir.empty())
      throw slam::InputError::in_file(a, "directory holds no .all/.kmall/.gsf/.xtf file");
    out.insert(out.end(), in_dir.begin(), in_dir.end());
  }
  return out;
}

/// A survey directory is never mixed with an older one: a non-empty --out needs --force.
void refuse_non_empty(const fs::path& out, bool force) {
  std::error_code ec;
  if (force || !fs::is_directory(out, ec) || fs::is_empty(out, ec)) return;
  std::string names;
  int n = 0;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (n++ < 5) names += (names.empty() ? "" : ", ") + e.path().filename().string();
  throw slam::InputError::in_file(
      out.string(), "output directory is not empty (holds " + names + (n > 5 ? ", ..." : "") +
                        "): use --force to replace the survey it holds");
}

RegisterCommand reg_import(
    "import", "Convert Kongsberg .all/.kmall, GSF or XTF files to an interchange survey directory",
    [](CLI::App& sub) {
      auto files = std::make_shared<std::vector<std::string>>();
      auto out = std::make_shared<std::string>();
      auto zone = std::make_shared<int>(0);
      auto force = std::make_shared<bool>(false);
      sub.add_option("files", *files, "Vendor files or directories of them")->required();
      sub.add_option("--out", *out, "Output survey directory")->required();
      sub.add_option("--utm-zone", *zone, "UTM zone 1..60 (default: zone of the first position)")
          ->check(CLI::Range(0, 60));
      sub.add_flag("--force", *force,
                   "write into a non-empty --out, replacing the survey files it holds (nav.csv, "
                   "pings.csv, survey.yaml, nav_truth.csv, sim.yaml, spikes.csv)");
      auto format = std::make_shared<std::string>("csv");
      sub.add_option("--format", *format,
                     "how the pings are written: csv (pings.csv) | bin (pings.bin, compact "
                     "binary, docs/formats.md)")
          ->check(CLI::IsMember({"csv", "bin"}));
      return std::function<int()>([files, out, zone, force, format]() {
        slam::PingsFormat f = slam::PingsFormat::kCsv;
        slam::parse_enum(*format, &f);
        refuse_non_empty(*out, *force);
        slam::OutputDir dir(*out);  // locked; --out untouched unless the import succeeds
        slam::VendorReadOptions options;
        options.utm_zone = *zone;
        slam::VendorReadReport report;
        const slam::Survey survey = slam::read_vendor_files(expand(*files), options, &report);
        for (const auto& f : report.files)
          std::cout << f.path << ": " << f.format << " " << (f.sonar.empty() ? "?" : f.sonar)
                    << ", " << f.records_read << " records, " << f.pings << " pings, " << f.fixes
                    << " position fixes\n";
        for (const auto& f : report.files)
          if (f.gates.total() > 0) std::cerr << "bathyslam: warning: " << f.gates.summary() << "\n";
        for (const auto& s : report.skipped)
          std::cerr << "bathyslam: warning: " << s.file << ": byte " << s.offset << ": " << s.why
                    << " (skipped)\n";
        if (report.duplicates.dropped > 0)
          std::cerr << "bathyslam: warning: " << report.duplicates.summary() << "\n";
        if (survey.pings.empty()) {  // after the warnings, which say why
          std::string names;
          for (const auto& f : report.files) names += (names.empty() ? "" : ", ") + f.path;
          throw slam::InputError("no readable pings in " + names);
        }
        slam::write_survey_dir(survey, dir.staging(), f);
        for (const std::string& f : slam::survey_dir_files()) dir.remove_on_commit(f);
        dir.commit();
        std::cout << "wrote " << *out << ": " << survey.pings.size() << " pings, "
                  << survey.sounding_count(true) << " valid soundings, " << survey.nav.size()
                  << " nav samples, EPSG:" << survey.geo.epsg() << " (" << report.records_skipped()
                  << " damaged records skipped)\n";
        return 0;
      });
    });

}  // namespace
}  // namespace bathyslam_app
