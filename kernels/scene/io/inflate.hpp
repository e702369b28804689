#pragma once
// Decompressing voxel data stored with zlib: NRRD's gzip encoding and MetaImage's
// CompressedData (a zlib stream). Both headers are accepted (zlib detects which).
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace sortlast {

// Inflates the compressed bytes that follow in `in` (at most `available` of them) into exactly
// `need` bytes. Throws std::runtime_error naming `file` when the data is corrupt, ends early
// (truncated), or decompresses to more or fewer than `need` bytes; `what` describes the
// voxels for the message (e.g. "256 x 256 x 108 int16 voxels"). A need larger than deflate's
// maximum ratio (1032:1) allows from `available` bytes is rejected before allocating.
std::vector<unsigned char> inflate_exact(std::istream& in, const std::string& file,
                                         std::uint64_t available, std::uint64_t need,
                                         const std::string& what);

} // namespace sortlast
