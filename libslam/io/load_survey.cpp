#include "io/load_survey.hpp"

#include <iostream>

#include "core/error.hpp"
#include "io/survey_csv.hpp"
#include "io/vendor.hpp"

namespace slam {
namespace fs = std::filesystem;

Survey load_survey(const fs::path& path) {
  if (!fs::exists(path)) throw InputError::in_file(path.string(), "no such file or directory");
  if (fs::is_directory(path) && fs::exists(path / "nav.csv"))
    return read_survey_dir(path, &std::cerr);
  if ((fs::is_directory(path) && !vendor_files_in(path).empty()) ||
      (fs::is_regular_file(path) && is_vendor_file(path)))
    return load_vendor_survey(path, {}, &std::cerr);
  throw InputError::in_file(
      path.string(),
      "not a survey: expected an interchange directory with nav.csv and "
      "pings.csv, or Kongsberg .all/.kmall or GSF files (see docs/formats.md)");
}

}  // namespace slam
