#include "tests/support/volume_writers.hpp"

#include <nifti2_io.h>

#include <gdcmAttribute.h>
#include <gdcmImageWriter.h>
#include <gdcmMediaStorage.h>
#include <gdcmTrace.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace sortlast::testing {

void write_nrrd(const std::string& file, const Int16Volume& v) {
  std::ofstream out(file, std::ios::binary);
  out << fmt::format("NRRD0004\ntype: int16\ndimension: 3\nsizes: {} {} {}\nspacings: {} {} {}\n"
                     "endian: little\nencoding: raw\n\n",
                     v.dims[0], v.dims[1], v.dims[2], v.spacing[0], v.spacing[1], v.spacing[2]);
  out.write(reinterpret_cast<const char*>(v.values.data()),
            std::streamsize(v.values.size() * sizeof(std::int16_t)));
  if (!out) throw std::runtime_error("cannot write " + file);
}

void write_nifti(const std::string& file, const Int16Volume& v, bool sform) {
  const std::int64_t dims[8] = {3, v.dims[0], v.dims[1], v.dims[2], 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, NIFTI_TYPE_INT16, 1);
  if (!nim) throw std::runtime_error("nifti_make_new_nim failed");
  std::memcpy(nim->data, v.values.data(), v.values.size() * sizeof(std::int16_t));
  nim->dx = nim->pixdim[1] = v.spacing[0];
  nim->dy = nim->pixdim[2] = v.spacing[1];
  nim->dz = nim->pixdim[3] = v.spacing[2];
  nim->xyz_units = NIFTI_UNITS_MM;
  nim->qform_code = 1; // identity rotation: the qform's steps are pixdim
  nim->quatern_b = nim->quatern_c = nim->quatern_d = 0.0;
  nim->qfac = 1.0;
  if (sform) {
    nim->sform_code = 1;
    const double c = std::cos(0.5), s = std::sin(0.5);
    std::memset(&nim->sto_xyz, 0, sizeof(nim->sto_xyz));
    nim->sto_xyz.m[0][0] = c * v.spacing[0];
    nim->sto_xyz.m[1][0] = s * v.spacing[0];
    nim->sto_xyz.m[0][1] = -s * v.spacing[1];
    nim->sto_xyz.m[1][1] = c * v.spacing[1];
    nim->sto_xyz.m[2][2] = v.spacing[2];
    nim->sto_xyz.m[3][3] = 1.0;
    nim->dx = nim->pixdim[1] = 7.0; // wrong on purpose: the sform is what places the voxels
    nim->dy = nim->pixdim[2] = 7.0;
    nim->dz = nim->pixdim[3] = 7.0;
    nim->qform_code = 0;
  }
  if (nifti_set_filenames(nim, file.c_str(), 0, 1) != 0) {
    nifti_image_free(nim);
    throw std::runtime_error("nifti_set_filenames failed for " + file);
  }
  nifti_image_write(nim);
  nifti_image_free(nim);
  if (!std::filesystem::exists(file)) throw std::runtime_error("nifti did not write " + file);
}

std::vector<std::string> write_dicom_series(const std::string& dir, const Int16Volume& v,
                                            const DicomSeriesOptions& o) {
  std::filesystem::create_directories(dir);
  gdcm::Trace::SetWarning(false); // "no PhotometricInterpretation found": it is set on the image
  const int nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
  std::vector<std::string> names;
  for (int k = 0; k < nz; ++k) {
    // shuffled: k times a constant modulo a prime, a bijection whose order is neither the
    // slices' nor its reverse
    const std::uint64_t id =
        o.shuffled_names ? (std::uint64_t(k) * 2654435761u) % 1000003u : std::uint64_t(k);
    const std::string name = fmt::format("IM{:07d}", id);
    names.push_back(name);
    gdcm::ImageWriter w;
    gdcm::Image& img = w.GetImage();
    img.SetNumberOfDimensions(2);
    img.SetDimension(0, unsigned(nx));
    img.SetDimension(1, unsigned(ny));
    img.SetPixelFormat(o.unsigned_storage ? gdcm::PixelFormat::UINT16 : gdcm::PixelFormat::INT16);
    img.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    const double origin[3] = {-10.0, -20.0, o.first_z - k * v.spacing[2]};
    const double cosines[6] = {1, 0, 0, 0, 1, 0};
    img.SetOrigin(origin);
    img.SetOrigin(2, origin[2]); // a 2-D image's SetOrigin(array) keeps only x and y
    img.SetDirectionCosines(cosines);
    img.SetSpacing(0, v.spacing[0]);
    img.SetSpacing(1, v.spacing[1]);
    img.SetSpacing(2, v.spacing[2]);
    img.SetSlope(1.0);
    img.SetIntercept(o.unsigned_storage ? -1024.0 : 0.0);
    std::vector<std::int16_t> slice(std::size_t(nx) * ny);
    std::memcpy(slice.data(), v.values.data() + std::size_t(k) * slice.size(),
                slice.size() * sizeof(std::int16_t));
    if (o.unsigned_storage)
      for (auto& s : slice) // HU + 1024 as uint16: the same bits reinterpreted
        s = static_cast<std::int16_t>(static_cast<std::uint16_t>(s + 1024));
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetByteValue(reinterpret_cast<const char*>(slice.data()),
                        std::uint32_t(slice.size() * sizeof(std::int16_t)));
    img.SetDataElement(pixels);
    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    gdcm::Attribute<0x0008, 0x0016> sop_class;
    sop_class.SetValue(gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage));
    ds.Replace(sop_class.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0060> modality;
    modality.SetValue("CT");
    ds.Replace(modality.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x000e> series;
    series.SetValue(o.series_uid);
    ds.Replace(series.GetAsDataElement());
    gdcm::Attribute<0x0018, 0x0050> thickness;
    thickness.SetValue(v.spacing[2]);
    ds.Replace(thickness.GetAsDataElement());
    const std::string path = (std::filesystem::path(dir) / name).string();
    w.SetFileName(path.c_str());
    if (!w.Write()) throw std::runtime_error("GDCM could not write " + path);
  }
  return names;
}

} // namespace sortlast::testing
