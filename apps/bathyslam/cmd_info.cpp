// bathyslam info FILE...: what a vendor file holds (sonar, time span, pings, soundings,
// depth range, track, first/last position, records read and skipped); for an interchange
// directory or a pings.bin file, its pings and soundings (pings.bin is streamed, not held).
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "core/error.hpp"
#include "io/pings_bin.hpp"
#include "io/survey_csv.hpp"
#include "io/vendor.hpp"
#include "io/vendor_summary.hpp"

namespace bathyslam_app {
namespace {
namespace fs = std::filesystem;

struct PingTally {
  std::size_t pings = 0, soundings = 0, valid = 0;
  double t0 = 0, t1 = 0, depth_min = 1e300, depth_max = -1e300;
  void add(const slam::Ping& p) {
    if (pings++ == 0) t0 = p.time;
    t1 = p.time;
    for (const slam::Beam& b : p.beams) {
      ++soundings;
      if (b.flag != 0) continue;
      ++valid;
      depth_min = std::min(depth_min, static_cast<double>(b.depth));
      depth_max = std::max(depth_max, static_cast<double>(b.depth));
    }
  }
  void print(std::ostream& os) const {
    os << "  pings        " << pings << "\n  soundings    " << soundings << " (" << valid
       << " valid)\n  time span    " << t1 - t0 << " s\n";
    if (valid > 0)
      os << "  beam depth   " << depth_min << " .. " << depth_max << " m below the vehicle\n";
  }
};

// A pings.bin file or an interchange directory: its pings, streamed from pings.bin.
void interchange_info(const fs::path& path) {
  const bool dir = fs::is_directory(path);
  const fs::path bin = dir ? path / "pings.bin" : path;
  PingTally tally;
  slam::GateReport gates;
  std::string format;
  std::size_t nav = 0;
  if (fs::exists(bin)) {
    slam::PingsBinReader reader(bin, &gates);
    format = std::string("pings.bin version 1") + (reader.has_sigmas() ? ", with sigmas" : "") +
             ", " + std::to_string(reader.file_size()) + " bytes";
    slam::Ping p;
    while (reader.next(p)) tally.add(p);
  } else {
    const slam::Survey s = slam::read_survey_dir(path);
    for (const slam::Ping& p : s.pings) tally.add(p);
    format = "pings.csv";
  }
  if (dir) {
    slam::GeoReference geo;
    nav = slam::read_nav_csv(path / "nav.csv", geo).size();
  }
  std::cout << path.string() << ": interchange survey (" << format << ")\n";
  tally.print(std::cout);
  if (dir) std::cout << "  nav samples  " << nav << "\n";
  if (gates.total() > 0) std::cout << "  rejected     " << gates.summary() << "\n";
}

RegisterCommand reg_info(
    "info", "Summarise .all/.kmall, GSF or XTF files, pings.bin or an interchange directory",
    [](CLI::App& sub) {
      auto files = std::make_shared<std::vector<std::string>>();
      sub.add_option("files", *files,
                     "Vendor files (.all, .kmall, .gsf, .xtf), pings.bin files or interchange "
                     "directories")
          ->required();
      return std::function<int()>([files]() {
        std::vector<slam::VendorFile> all;
        for (const std::string& path : *files) {
          if (!fs::exists(path)) throw slam::InputError::in_file(path, "no such file or directory");
          if ((fs::is_directory(path) && fs::exists(fs::path(path) / "nav.csv")) ||
              fs::path(path).extension() == ".bin") {
            interchange_info(path);
            continue;
          }
          all.push_back(slam::read_vendor_file(path));
          std::cout << slam::format_summary(slam::summarize(all.back()), all.back());
          if (all.back().gates.total() > 0)
            std::cout << "  rejected     " << all.back().gates.summary() << "\n";
        }
        if (all.size() > 1) {  // the merged survey, as `import` and `run` see it
          slam::DuplicatePingReport duplicates;
          const slam::Survey s = slam::georeference_vendor_files(std::move(all), {}, &duplicates);
          std::cout << "merged survey: " << s.pings.size() << " pings, " << s.sounding_count(true)
                    << " valid soundings, EPSG:" << s.geo.epsg();
          if (!s.nav.empty()) std::cout << ", " << s.nav.back().time - s.nav.front().time << " s";
          std::cout << "\n";
          if (duplicates.dropped > 0) std::cout << "  " << duplicates.summary() << "\n";
        }
        return 0;
      });
    });

}  // namespace
}  // namespace bathyslam_app
