// The volume readers from hostile bytes: NRRD (raw and gzip encodings, attached or detached
// data), MetaImage (.mhd with its data file, raw or zlib-compressed), headerless raw, NIfTI
// (libnifti2) and DICOM series (GDCM).
// Input: byte 0 picks the reader; for NRRD and MetaImage the header runs to the first NUL byte and
// the rest is written as the data file "volume.raw" beside it (headers may name it, or carry
// their data inline); for raw, bytes 1-6 are three little-endian uint16 dims (each at most 64),
// byte 7 the voxel type and endianness, and the rest the file; for NIfTI the rest is the .nii
// file; for DICOM it is one slice in a series directory of its own.
#include "scene/io/volume_io.hpp"
#include "tests/fuzz/fuzz_input.hpp"

#include <algorithm>
#include <cstring>
#include <exception>
#include <filesystem>

using namespace sortlast;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int reader = data[0] % 5;
  ++data;
  --size;
  try {
    if (reader < 2) {
      const auto* nul = static_cast<const std::uint8_t*>(std::memchr(data, 0, size));
      const std::size_t header = nul ? std::size_t(nul - data) : size;
      const std::size_t rest = nul ? size - header - 1 : 0;
      fuzz::write_input("volume.raw", nul ? nul + 1 : data, rest);
      if (reader == 0)
        load_nrrd(fuzz::write_input("volume.nrrd", data, header));
      else
        load_metaimage(fuzz::write_input("volume.mhd", data, header));
    } else if (reader == 3) {
      load_nifti(fuzz::write_input("volume.nii", data, size));
    } else if (reader == 4) {
      std::filesystem::create_directories(fuzz::scratch() / "series");
      fuzz::write_input("series/slice", data, size);
      load_dicom_series((fuzz::scratch() / "series").string());
    } else {
      if (size < 7) return 0;
      RawSpec spec;
      for (int i = 0; i < 3; ++i)
        spec.dims[std::size_t(i)] = std::min(64, data[2 * i] | (data[2 * i + 1] << 8));
      const VoxelType types[] = {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32};
      spec.type = types[data[6] & 3];
      spec.endian = (data[6] & 4) ? Endian::Big : Endian::Little;
      spec.file = fuzz::write_input("volume.raw", data + 7, size - 7);
      load_raw(spec);
    }
  } catch (const std::exception&) {
    // refused with a reason
  }
  return 0;
}
