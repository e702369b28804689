#pragma once
// Loading real volume data: headerless raw files (dimensions, voxel type and endianness given
// by the caller) and NRRD files (raw encoding, attached or detached data). Every problem is a
// std::runtime_error naming the file and what was expected.
#include "volume.hpp"

#include <array>
#include <string>

namespace sortlast {

enum class VoxelType { U8, U16 };
enum class Endian { Little, Big };

struct RawSpec {
  std::string file;
  std::array<int, 3> dims{0, 0, 0};
  VoxelType type = VoxelType::U8;
  Endian endian = Endian::Little;
  float value_max = 0.0f; // 0: the type's maximum (255 or 65535)
};

Volume load_raw(const RawSpec& spec);
Volume load_nrrd(const std::string& file, float value_max = 0.0f);

// Throws std::invalid_argument for names other than uint8/uint16 and little/big.
VoxelType parse_voxel_type(const std::string& name);
Endian parse_endian(const std::string& name);

} // namespace sortlast
