#pragma once
// eXtended Triton Format (XTF) reader for multibeam bathymetry, after Triton Imaging's
// "XTF File Format" (rev. 35-40) and, for the embedded R2Sonic data, the R2Sonic
// 2020-2026 operation manual's BTH0 description. Reads the 1024-byte file header (sonar,
// channel info with its offsets), QINSy R2Sonic bathymetry packets (type 65: an XTF ping
// header followed by a big-endian R2Sonic BTH0 packet: travel times, beam angles,
// quality), attitude (type 3) and raw position (type 107) packets; every other packet
// type is counted by name and skipped. A packet is used only if its 0xFACE magic and
// length fit; otherwise it is reported with its byte offset and the reader
// resynchronises on the next plausible packet. Offsets and conventions:
// docs/formats_vendor.md.
#include <cstdint>
#include <string>

#include "io/vendor_file.hpp"

namespace slam {

/// True if the buffer starts like an XTF file (format byte 123, then a 0xFACE packet at
/// the end of the file header, or a file of exactly a header).
bool looks_like_xtf(const std::uint8_t* data, std::size_t size);

/// Parses an in-memory XTF file; `name` is used in messages. Throws InputError if the
/// buffer has no XTF file header.
VendorFile parse_xtf(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace slam
