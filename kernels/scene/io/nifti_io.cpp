// NIfTI-1 and NIfTI-2 volumes (.nii, .nii.gz, .hdr/.img) through Debian's libnifti2, which reads
// both versions, inflates gzip and swaps bytes to the host's order. The header is read first and
// checked (dimensions, voxel type, one volume) before the voxels are loaded, so that a hostile
// header cannot make the library allocate what the machine does not have.
#include "scene/io/volume_io.hpp"
#include "scene/io/voxel_decode.hpp"

#include <nifti2_io.h>

#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sortlast {

namespace {
struct NiftiFree {
  void operator()(nifti_image* nim) const { nifti_image_free(nim); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiFree>;

VoxelType nifti_voxel_type(const std::string& file, int datatype) {
  switch (datatype) {
  case NIFTI_TYPE_UINT8:
    return VoxelType::U8;
  case NIFTI_TYPE_UINT16:
    return VoxelType::U16;
  case NIFTI_TYPE_INT16:
    return VoxelType::I16;
  case NIFTI_TYPE_FLOAT32:
    return VoxelType::F32;
  default:
    throw std::runtime_error(fmt::format("{}: datatype {} ({}): expected uint8, uint16, int16 or "
                                         "float32",
                                         file, datatype, nifti_datatype_string(datatype)));
  }
}

// The length of column `c` of a transform's 3x3 part: the step in millimetres along voxel axis c.
double column_norm(const nifti_dmat44& m, int c) {
  return std::sqrt(m.m[0][c] * m.m[0][c] + m.m[1][c] * m.m[1][c] + m.m[2][c] * m.m[2][c]);
}

// Spacing from the transform that places the voxels: sform if set (scanner or template space),
// else qform, else the bare pixdim. Orientation and origin are not used: the renderer's camera
// orbits the volume's own box.
Spacing nifti_spacing(const std::string& file, const nifti_image& nim) {
  double s[3] = {nim.dx, nim.dy, nim.dz};
  const char* source = "pixdim";
  if (nim.sform_code > 0 || nim.qform_code > 0) {
    const nifti_dmat44& m = nim.sform_code > 0 ? nim.sto_xyz : nim.qto_xyz;
    source = nim.sform_code > 0 ? "sform" : "qform";
    for (int c = 0; c < 3; ++c)
      s[c] = column_norm(m, c);
  }
  for (double v : s)
    if (!std::isfinite(v) || v <= 0.0 || v > 1e30)
      throw std::runtime_error(fmt::format("{}: {} spacing {} x {} x {}: expected positive "
                                           "finite voxel sizes",
                                           file, source, s[0], s[1], s[2]));
  return {float(s[0]), float(s[1]), float(s[2])};
}
// The library allocates the whole volume before it reads a byte of it, so a header that claims
// more voxels than its file holds is refused first: against the data file's size, or, gzipped,
// against the gzip trailer's length of the uncompressed stream (modulo 4 GiB, so checked only
// below that).
void check_data_size(const std::string& file, const nifti_image& nim, std::uint64_t need) {
  const std::string data = nim.iname ? nim.iname : file;
  const std::uint64_t offset = nim.iname_offset > 0 ? std::uint64_t(nim.iname_offset) : 0;
  const std::uint64_t size = detail::regular_file_size(data, "NIfTI data file");
  std::uint64_t available = size > offset ? size - offset : 0;
  const bool gz = data.size() > 3 && data.compare(data.size() - 3, 3, ".gz") == 0;
  if (gz) {
    if (offset + need >= (1ull << 32)) return; // the trailer cannot tell
    std::ifstream in(data, std::ios::binary);
    unsigned char trailer[4] = {0, 0, 0, 0};
    if (size >= 18) {
      in.seekg(static_cast<std::streamoff>(size - 4));
      in.read(reinterpret_cast<char*>(trailer), 4);
    }
    const std::uint64_t isize = std::uint64_t(trailer[0]) | std::uint64_t(trailer[1]) << 8 |
                                std::uint64_t(trailer[2]) << 16 | std::uint64_t(trailer[3]) << 24;
    available = isize > offset ? isize - offset : 0;
  }
  if (available < need)
    throw std::runtime_error(
        fmt::format("{}: the header needs {} bytes of voxels, but only {} {} it (truncated?)", file,
                    need, available, gz ? "uncompressed bytes follow" : "bytes follow"));
}
} // namespace

Volume load_nifti(const std::string& file, float value_max) {
  detail::regular_file_size(file);
  nifti_set_debug_level(0); // the library's own messages go to stderr: ours say it in one line
  NiftiPtr nim(nifti_image_read(file.c_str(), 0));
  if (!nim)
    throw std::runtime_error(
        fmt::format("{}: not a readable NIfTI-1 or NIfTI-2 file (header or data file)", file));
  for (int d = 4; d <= 7; ++d)
    if (nim->ndim >= d && nim->dim[d] > 1)
      throw std::runtime_error(fmt::format(
          "{}: dim[{}] = {}: expected one 3-D volume (a time series or vector image has more)",
          file, d, nim->dim[d]));
  const VoxelType type = nifti_voxel_type(file, nim->datatype);
  const auto dims = detail::checked_dims(file, "dim", {nim->nx, nim->ny, nim->nz}, type);
  const Spacing spacing = nifti_spacing(file, *nim);
  check_data_size(file, *nim,
                  detail::bytes_per_voxel(type) * std::uint64_t(dims[0]) * std::uint64_t(dims[1]) *
                      std::uint64_t(dims[2]));
  if (nifti_image_load(nim.get()) != 0 || nim->data == nullptr)
    throw std::runtime_error(
        fmt::format("{}: cannot read the voxels (truncated or corrupt)", file));
  const std::size_t bytes_size =
      std::size_t(detail::bytes_per_voxel(type)) * std::size_t(dims[0]) * dims[1] * dims[2];
  std::vector<unsigned char> bytes(bytes_size);
  std::memcpy(bytes.data(), nim->data, bytes_size);
  const double slope = nim->scl_slope, inter = nim->scl_inter;
  nim.reset(); // the library's copy of the voxels, before the decoded one is made
  // the library has swapped the voxels to this machine's order
  Volume v = detail::decode_voxels(file, bytes, dims, type, Endian::Little, value_max, spacing);
  // scl_slope 0 means "no scaling" (NIfTI-1 standard); otherwise value = slope * voxel + inter
  if (slope != 0.0 && std::isfinite(slope) && std::isfinite(inter) && (slope != 1.0 || inter != 0))
    v.set_to_value(v.to_value().then({slope, inter}));
  return v;
}

} // namespace sortlast
