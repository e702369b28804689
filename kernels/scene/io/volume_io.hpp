#pragma once
// Loading real volume data into the value convention of volume.hpp: headerless raw files
// (dimensions, voxel type, endianness and spacing given by the caller), NRRD (raw or gzip
// encoding, attached or detached data, `spacings` or `space directions`), MetaImage
// (.mha with LOCAL data, .mhd with a data file; optionally zlib-compressed), NIfTI-1/2 (.nii,
// .nii.gz, through libnifti2) and DICOM series (a directory of slices, through GDCM). Voxel
// types uint8, uint16, int16 and float32 (DICOM: the integer ones). Every problem is a one-line
// std::runtime_error naming the file and what was wrong; sizes are checked (at most 2^31 voxels,
// byte counts that match) before anything large is allocated.
#include "scene/volume.hpp"

#include <array>
#include <string>

namespace sortlast {

enum class VoxelType { U8, U16, I16, F32 };
enum class Endian { Little, Big };

struct RawSpec {
  std::string file;
  std::array<int, 3> dims{0, 0, 0};
  VoxelType type = VoxelType::U8;
  Endian endian = Endian::Little;
  float value_max = 0.0f; // 0: the type's maximum (255 or 65535); unsigned types only
  Spacing spacing{1.0f, 1.0f, 1.0f};
};

Volume load_raw(const RawSpec& spec);
// value_max > 0 overrides the normalisation of unsigned data (an error for int16 and float32,
// whose storage map is fixed by the loader).
Volume load_nrrd(const std::string& file, float value_max = 0.0f);
Volume load_metaimage(const std::string& file, float value_max = 0.0f);
// Spacing from the sform, else the qform, else pixdim; scl_slope/scl_inter compose with the
// stored value map (volume.hpp). One 3-D volume: dim[4..7] must be 1.
Volume load_nifti(const std::string& file, float value_max = 0.0f);
// The slices of one series in `directory`, sorted by position along the slice normal; spacing
// from Pixel Spacing and the positions' step; Rescale Slope/Intercept compose with the stored
// value map. Mixed series, sizes, orientations or rescales, and gaps, are refused (dicom_io.cpp).
Volume load_dicom_series(const std::string& directory, float value_max = 0.0f);
// A volume file's format by its extension, in any case: "nrrd" (.nrrd/.nhdr), "metaimage"
// (.mha/.mhd), "nifti" (.nii/.nii.gz/.hdr), "dicom" for a directory (a series); "" otherwise.
std::string volume_file_format(const std::string& file);
// By volume_file_format; throws std::runtime_error for an unknown extension.
Volume load_volume_file(const std::string& file, float value_max = 0.0f);

// Throws std::invalid_argument for names other than uint8/uint16/int16/float32, little/big.
VoxelType parse_voxel_type(const std::string& name);
const char* voxel_type_name(VoxelType type);
Endian parse_endian(const std::string& name);

} // namespace sortlast
