#include "io/fixes_csv.hpp"

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text_format.hpp"
#include "io/csv_reader.hpp"

namespace slam {

std::vector<PositionFix> read_fixes_csv(const std::filesystem::path& file) {
  CsvReader csv(file);
  const int t = csv.require("time"), x = csv.require("x"), y = csv.require("y");
  const int sh = csv.require("sigma_h");
  const int d = csv.column("depth"), sv = csv.column("sigma_v");
  if ((d < 0) != (sv < 0)) csv.fail("depth and sigma_v come together (one of them is missing)");
  std::vector<PositionFix> out;
  while (csv.next()) {
    PositionFix f;
    f.time = csv.number(t);
    f.x = csv.number(x);
    f.y = csv.number(y);
    f.sigma_h = csv.number(sh);
    if (!(f.sigma_h > 0)) csv.fail("sigma_h must be positive");
    if (d >= 0 && !csv.text(d).empty()) {
      f.depth = csv.number(d);
      f.sigma_v = csv.number(sv);
      if (!(f.sigma_v > 0)) csv.fail("sigma_v must be positive");
    }
    if (!out.empty() && f.time < out.back().time)
      csv.fail("time " + fixed(f.time, 3) + " is before the previous fix's " +
               fixed(out.back().time, 3));
    out.push_back(f);
  }
  return out;
}

void write_fixes_csv(const std::filesystem::path& file, const std::vector<PositionFix>& fixes) {
  bool depth = false;
  for (const PositionFix& f : fixes) depth |= !std::isnan(f.depth);
  AtomicFile out(file);
  auto& os = out.stream();
  os << "time,x,y,sigma_h" << (depth ? ",depth,sigma_v" : "") << "\n";
  for (const PositionFix& f : fixes) {
    os << fixed(f.time, 3) << "," << fixed(f.x, 3) << "," << fixed(f.y, 3) << ","
       << fixed(f.sigma_h, 3);
    if (depth)
      os << "," << (std::isnan(f.depth) ? std::string() : fixed(f.depth, 3)) << ","
         << fixed(f.sigma_v, 3);
    os << "\n";
  }
  out.commit();
}

}  // namespace slam
