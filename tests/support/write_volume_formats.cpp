// Writes one CT-like volume (the belly phantom, in HU) as NRRD, NIfTI (.nii.gz) and a DICOM
// series, with a scenario beside each that renders it alike: the input of cli.volume_formats,
// which renders all three and requires the same image.
#include "scene/phantoms/phantoms.hpp"
#include "tests/support/volume_writers.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

using namespace sortlast;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write-volume-formats OUT_DIR\n");
    return 2;
  }
  try {
    const std::filesystem::path out = argv[1];
    std::filesystem::create_directories(out);
    const Volume phantom = make_phantom("belly", {48, 40, 36}, 1);
    testing::Int16Volume v;
    v.dims = phantom.dims();
    v.spacing = {0.7, 0.7, 1.5};
    for (std::uint16_t s : phantom.data()) // phantoms store HU + 1024
      v.values.push_back(static_cast<std::int16_t>(int(s) - 1024));
    testing::write_nrrd((out / "v.nrrd").string(), v);
    testing::write_nifti((out / "v.nii.gz").string(), v);
    // the series holds slice k at decreasing z, so sorted by position it runs from the last
    // slice to the first: write the slices reversed to make the same volume
    testing::Int16Volume reversed = v;
    const std::size_t slice = std::size_t(v.dims[0]) * v.dims[1];
    for (int k = 0; k < v.dims[2]; ++k)
      std::copy(v.values.begin() + long(slice * std::size_t(v.dims[2] - 1 - k)),
                v.values.begin() + long(slice * std::size_t(v.dims[2] - k)),
                reversed.values.begin() + long(slice * std::size_t(k)));
    testing::write_dicom_series((out / "series").string(), reversed);
    const struct {
      const char* kind;
      const char* key;
      const char* path;
    } kinds[] = {{"nrrd", "file", "v.nrrd"},
                 {"nifti", "file", "v.nii.gz"},
                 {"dicom", "directory", "series"}};
    for (const auto& k : kinds)
      std::ofstream(out / fmt::format("{}.toml", k.kind))
          << fmt::format("[scene]\nvolume = \"{}\"\nscreen = [64, 64]\nviews = 2\n"
                         "elevation_deg = 20.0\ntransfer_function = \"ct-soft-tissue\"\n\n"
                         "[scene.{}]\n{} = \"{}\"\n\n[run]\nn = [8]\n",
                         k.kind, k.kind, k.key, k.path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "write-volume-formats: %s\n", e.what());
    return 1;
  }
  return 0;
}
