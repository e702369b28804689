#pragma once
// Shared by the raw, NRRD and MetaImage readers: size checks, reading (or inflating) the voxel
// bytes, and converting them to a Volume in the convention of volume.hpp.
#include "scene/io/volume_io.hpp"

#include <array>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace sortlast::detail {

std::uint64_t bytes_per_voxel(VoxelType type);

// The grid of a file of `type` voxels, checked before anything is allocated: each extent in
// [1, 2^31], an estimate of the memory reading it takes within the machine's (with the
// estimate in the message; memory_estimate.hpp), at most 2^31 voxels; else a runtime_error
// naming the file and `field` (e.g. "sizes", "DimSize").
std::array<int, 3> checked_dims(const std::string& file, const std::string& field,
                                const std::array<long long, 3>& dims, VoxelType type);
// "256 x 256 x 108 int16 voxels"
std::string describe(const std::array<int, 3>& dims, VoxelType type);

// Throws unless the file exists and is a regular file (not a directory); returns its size.
std::uint64_t regular_file_size(const std::string& file, const char* what = "volume file");

// The voxel bytes that follow in `in` (at most `available` bytes there): read as they are
// (which must be exactly the needed count) or inflated (zlib or gzip).
std::vector<unsigned char> read_payload(std::istream& in, const std::string& file,
                                        std::uint64_t available, bool compressed,
                                        const std::array<int, 3>& dims, VoxelType type);

// Bytes (in `endian` order) to a Volume: stored values and value map per volume.hpp.
Volume decode_voxels(const std::string& file, const std::vector<unsigned char>& bytes,
                     const std::array<int, 3>& dims, VoxelType type, Endian endian, float value_max,
                     const Spacing& spacing);

// Parses a strictly positive finite number (spacing), else throws naming file and field.
float parse_positive(const std::string& file, const std::string& field, const std::string& text);

std::string trim(const std::string& s);

} // namespace sortlast::detail
