#include "eval/height_error.hpp"

#include <cmath>

namespace slam {

void HeightSums::add(const std::vector<Eigen::Vector3d>& m,
                     const std::function<double(double, double)>& seabed) {
  double ssm = 0, s1m = 0;
#pragma omp parallel for reduction(+ : ssm, s1m)
  for (long i = 0; i < static_cast<long>(m.size()); ++i) {
    const auto& p = m[static_cast<std::size_t>(i)];
    const double e = p.z() - seabed(p.x(), p.y());
    ssm += e * e;
    s1m += e;
  }
  ss += ssm, s1 += s1m;
  count += m.size();
}

HeightError HeightSums::result() const {
  HeightError h;
  h.count = count;
  if (count) h.rms = std::sqrt(ss / count), h.mean = s1 / count;
  return h;
}

HeightError height_error(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                         const std::function<double(double, double)>& seabed) {
  HeightSums sums;
  for (const auto& m : maps) sums.add(m, seabed);
  return sums.result();
}

}  // namespace slam
