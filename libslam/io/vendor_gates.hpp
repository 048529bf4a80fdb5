#pragma once
// The plausibility gates (io/plausibility.hpp) applied to one parsed vendor file.
#include "io/vendor_file.hpp"

namespace slam {

/// Drops, and counts in f.gates with the byte offset of the first few: implausible beams;
/// pings with a time before 1980, after 2100 or beyond the span of the file's position fixes,
/// a transducer depth out of range, a sound speed at the transducer outside 1400-1600 m/s (where
/// the record stores one), a non-finite heading or attitude; a second ping with the
/// same number, time and soundings (a file concatenated with itself; the two swaths of a
/// dual-head ping differ in their soundings and are both kept); positions, fixes and attitude
/// samples that are not finite or out of range (each with its record's offset). The readers add
/// the records of a datagram version whose layout they do not know to the same report.
void gate_vendor_file(VendorFile& f);

}  // namespace slam
