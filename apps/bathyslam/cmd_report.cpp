// bathyslam report --run DIR: draws report.html again from the files of a finished run.
#include <iostream>

#include "command.hpp"
#include "report/html_report.hpp"

namespace bathyslam_app {
namespace {

RegisterCommand reg(
    "report", "Draw the QC report (report.html) of a finished run again", [](CLI::App& sub) {
      auto dir = std::make_shared<std::string>();
      sub.add_option("--run", *dir, "output directory of `bathyslam run`")->required();
      return [dir]() {
        const slam::ReportSummary s = slam::render_report(*dir);
        std::cout << "QC report: " << s.file.string() << " (" << s.images << " maps, "
                  << s.bytes / 1024 << " KiB, " << s.seconds << " s); open it in a web browser\n";
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
