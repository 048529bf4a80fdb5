// bathyslam info FILE...: what a vendor file holds (sonar, time span, pings, soundings,
// depth range, track, first/last position, records read and skipped).
#include <iostream>

#include "command.hpp"
#include "io/vendor.hpp"
#include "io/vendor_summary.hpp"

namespace bathyslam_app {
namespace {

RegisterCommand reg_info("info", "Summarise .all/.kmall, GSF or XTF files", [](CLI::App& sub) {
  auto files = std::make_shared<std::vector<std::string>>();
  sub.add_option("files", *files, "Vendor files (.all, .kmall, .gsf, .xtf)")->required();
  return std::function<int()>([files]() {
    std::vector<slam::VendorFile> all;
    for (const std::string& path : *files) {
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
