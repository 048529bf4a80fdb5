// libFuzzer entry for one vendor reader (FUZZ_PARSE = parse_kongsberg_all, parse_kmall,
// parse_gsf or parse_xtf): parse, gate, summarise and georeference arbitrary bytes (also merged
// with a copy of itself, which must give each ping once). An
// InputError (not the format, nothing to georeference) is a valid outcome; anything else, a
// sanitizer report or a broken invariant is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "core/error.hpp"
#include "io/gsf.hpp"
#include "io/kmall.hpp"
#include "io/kongsberg_all.hpp"
#include "io/vendor.hpp"
#include "io/vendor_gates.hpp"
#include "io/vendor_summary.hpp"
#include "io/xtf.hpp"

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    slam::VendorFile f = slam::FUZZ_PARSE(data, size, "fuzz-input");
    for (const slam::SkippedRecord& s : f.skipped) check(s.offset < size || size == 0);
    for (const slam::VendorPing& p : f.pings) {
      check(p.offset < size);
      check(std::isfinite(p.time));
      for (const slam::Beam& b : p.beams) check(std::isfinite(b.depth) && std::isfinite(b.across));
    }
    slam::gate_vendor_file(f);  // as read_vendor_file() does
    using L = slam::PlausibilityLimits;
    for (const slam::VendorPing& p : f.pings) {
      for (const slam::Beam& b : p.beams) check(slam::beam_problem(b) == nullptr);
      check(!p.has_sound_speed ||
            (p.sound_speed >= L::kMinSoundSpeed && p.sound_speed <= L::kMaxSoundSpeed));
    }
    for (const slam::GeoFix& g : f.fixes) check(g.offset < size);
    for (const slam::AttitudeSample& a : f.attitude) check(a.offset < size);
    slam::summarize(f);
    // The file given twice merges to the same pings: every copy is a repeat.
    slam::DuplicatePingReport repeats;
    const slam::Survey twice = slam::georeference_vendor_files({f, f}, {}, &repeats);
    std::vector<slam::VendorFile> files;
    files.push_back(std::move(f));
    const slam::Survey s = slam::georeference_vendor_files(std::move(files));
    for (std::size_t i = 1; i < s.nav.size(); ++i) check(s.nav[i].time > s.nav[i - 1].time);
    check(twice.pings.size() == s.pings.size());
    check(repeats.dropped == static_cast<long>(s.pings.size()));
  } catch (const slam::InputError&) {
  }
  return 0;
}
