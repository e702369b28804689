// Scenario files: defaults, and a clear error naming file, line and key for bad input.
#include "tests/support/temp_dir.hpp"
#include "tools/run/case_runner.hpp"
#include "tools/study/reference_table.hpp"
#include "tools/study/scenario.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <string>

using namespace sortlast;
using namespace sortlast::app;
using Catch::Matchers::Contains;
using sortlast::testing::TempDir;

namespace {
// What a shipped file says, by a plain line scan (not the TOML loader under test): the value of
// `key = ...` in table [section], or, with `row`, of `key = ...` inside the inline table on the
// line `row = { ... }`. Quotes are stripped; a missing key fails the test.
std::string text_value(const std::string& path, const std::string& section, const std::string& key,
                       const std::string& row = "") {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line, table;
  while (std::getline(in, line)) {
    const std::string code = line.substr(0, line.find('#'));
    if (code.rfind('[', 0) == 0) {
      table = code.substr(1, code.find(']') - 1);
      continue;
    }
    if (table != section) continue;
    std::string rest = code;
    if (!row.empty()) {
      if (code.compare(0, row.size() + 1, row + " ") != 0) continue;
      const std::size_t at = code.find(key + " =");
      if (at == std::string::npos) continue;
      rest = code.substr(at);
    } else if (code.compare(0, key.size() + 1, key + " ") != 0) {
      continue;
    }
    std::string v = rest.substr(rest.find('=') + 1);
    v = v.substr(0, v.find_first_of(",}"));
    v.erase(0, v.find_first_not_of(" \t'\""));
    v.erase(v.find_last_not_of(" \t'\"") + 1);
    return v;
  }
  FAIL(path << ": no " << key << " in [" << section << "] " << row);
  return "";
}
double number_value(const std::string& path, const std::string& section, const std::string& key,
                    const std::string& row = "") {
  const std::string v = text_value(path, section, key, row);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  REQUIRE(*end == '\0');
  return x;
}
} // namespace

TEST_CASE("a minimal scenario gets the study's defaults", "[scenario]") {
  const TempDir dir("scenario-min");
  const Scenario s = load_scenario(dir.write("a.toml", "[scene]\nvolume = \"belly\"\n"));
  REQUIRE(s.scene.size == std::array<int, 3>{512, 512, 730});
  REQUIRE(s.scene.width == 512);
  REQUIRE(s.scene.sweep.views == 1);
  REQUIRE(s.run.n == std::vector<int>{1});
  REQUIRE(s.run.methods.size() == 7);
  REQUIRE(s.run.model == "CM02");
  REQUIRE(s.scene.pixel_size == 0.0f); // fitted
  const Scenario c = load_scenario(dir.write("c.toml", "[scene]\nvolume = \"cube\"\n"));
  REQUIRE(c.scene.size == std::array<int, 3>{256, 256, 256});
  REQUIRE(c.scene.pixel_size == 1.0f); // one voxel per pixel: small on screen
}

TEST_CASE("the flagship scenario parses", "[scenario]") {
  const Scenario s = load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/table2.toml");
  REQUIRE(s.scene.volume == "belly-v3");
  REQUIRE(s.run.n == std::vector<int>{64});
  REQUIRE(s.run.reference.find("reference/table2.toml") != std::string::npos);
  REQUIRE(s.scene.sweep.views >= 8);
}

TEST_CASE("file volumes: spacing, rescale, HU transfer functions, MetaImage", "[scenario]") {
  const TempDir dir("scenario-files");
  const Scenario raw = load_scenario(dir.write(
      "r.toml",
      "[scene]\nvolume = \"raw\"\nrescale = [2.5, -100]\n[scene.raw]\nfile = "
      "\"v.raw\"\ndims = [4, 5, 6]\ntype = \"int16\"\nendian = \"big\"\nspacing = [0.5, "
      "0.5, 2]\n[scene.transfer_function]\nunits = \"hu\"\npoints = [[-1000, 0, 0, 0, 0], "
      "[1000, 1, 1, 1, 1]]\n"));
  REQUIRE(raw.scene.raw.type == VoxelType::I16);
  REQUIRE(raw.scene.raw.endian == Endian::Big);
  REQUIRE(raw.scene.raw.spacing == Spacing{0.5f, 0.5f, 2.0f});
  REQUIRE(raw.scene.rescale == ValueMap{2.5, -100.0});
  REQUIRE(raw.scene.tf_units == TfUnits::Value);
  REQUIRE(raw.scene.transfer_function.front().value == -1000.0f);
  const Scenario mha = load_scenario(dir.write(
      "m.toml", "[scene]\nvolume = \"metaimage\"\n[scene.metaimage]\nfile = \"ct/v.mha\"\n"));
  REQUIRE(mha.scene.volume_file == dir.file("ct/v.mha"));
  REQUIRE_FALSE(mha.scene.rescale);
  REQUIRE(mha.scene.tf_units == TfUnits::Normalised);
}

TEST_CASE("the real CT scenarios parse", "[scenario]") {
  for (const char* name : {"cranium-ct", "chest-ct"}) {
    const Scenario s =
        load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/" + name + ".toml");
    REQUIRE(s.scene.volume == "nrrd");
    REQUIRE(s.scene.volume_file.find("shared/data/") != std::string::npos);
    REQUIRE(s.scene.width == 512);
    REQUIRE(s.scene.sweep.views == 12);
    REQUIRE(s.run.n == std::vector<int>{64});
    REQUIRE(s.run.methods.size() == 7);
  }
}

TEST_CASE("NIfTI and DICOM scenes name their file or directory relative to the scenario",
          "[scenario]") {
  const TempDir dir("scenario-nifti-dicom");
  const Scenario nii = load_scenario(dir.write(
      "n.toml", "[scene]\nvolume = \"nifti\"\n[scene.nifti]\nfile = \"ct/head.nii.gz\"\n"));
  REQUIRE(nii.scene.volume_file == dir.file("ct/head.nii.gz"));
  const Scenario dcm = load_scenario(
      dir.write("d.toml", "[scene]\nvolume = \"dicom\"\n[scene.dicom]\ndirectory = \"series\"\n"));
  REQUIRE(dcm.scene.volume_file == dir.file("series"));
  const Scenario example =
      load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/dicom-ct5n.toml");
  REQUIRE(example.scene.volume == "dicom");
  REQUIRE(example.scene.volume_file.find("data/ct5n-dicom") != std::string::npos);
  for (const char* name : {"validation-512", "validation-1024"}) {
    const Scenario v =
        load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/" + name + ".toml");
    REQUIRE(v.run.n == std::vector<int>{2});
    REQUIRE(v.run.methods.size() == 16);
  }
}

TEST_CASE("bad scenarios name the file, line and key", "[scenario][bad-input]") {
  const TempDir dir("scenario-bad");
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"[scene]\nvolume = \"belly\"\nbogus = 1\n", "a.toml:3: scene.bogus: unknown key"},
      {"[scene]\nvolume = \"belly\"\nviews = \"many\"\n",
       "a.toml:3: scene.views: expected a positive integer"},
      {"[scene]\nvolume = \"belly\"\nviews = 0\n",
       "a.toml:3: scene.views: expected a positive integer, got 0"},
      {"[scene]\nvolume = \"liver\"\n", "a.toml:2: scene.volume: 'liver' is not"},
      {"[scene]\nvolume = \"belly\"\nscreen = [512]\n", "scene.screen: expected [width, height]"},
      {"[scene]\nvolume = \"belly\"\nscreen = [0, 512]\n",
       "scene.screen: expected [width, height], each in [1, 16384]"},
      {"[scene]\nvolume = \"belly\"\n[run]\nn = [64, 6]\n",
       "a.toml:4: run.n: 6 is not a power of two"},
      {"[scene]\nvolume = \"belly\"\n[run]\nn = 64\n",
       "run.n: expected a list of processor counts"},
      {"[scene]\nvolume = \"belly\"\n[extra]\nx = 1\n", "a.toml:3: extra: unknown key"},
      {"[scene]\nvolume = \"belly\"\n[run]\nnoise = \"loud\"\n",
       "a.toml:4: run.noise: expected \"on\" or \"off\""},
      {"[scene]\nvolume = \"belly\"\n[run]\nnoise = true\n", "a.toml:4: run.noise: expected"},
      {"[scene]\nvolume = \"belly\"\n[run]\nseeds = 0\n",
       "a.toml:4: run.seeds: expected an integer in [1, 1000]"},
      {"[scene]\nviews = 3\n", "scene.volume: missing"},
      {"volume = \"belly\"\n", "unknown key"},
      {"[scene]\nvolume = \"belly\"\nviews = 3\nviews = 4\n", "a.toml:4:"}, // TOML syntax error
      {"[scene]\nvolume = \"raw\"\n", "scene.raw: missing table [scene.raw]"},
      {"[scene]\nvolume = \"raw\"\n[scene.raw]\nfile = \"v.raw\"\ndims = [2, 2]\n",
       "scene.raw.dims: expected [nx, ny, nz]"},
      {"[scene]\nvolume = \"raw\"\n[scene.raw]\nfile = \"v.raw\"\ndims = [2, 2, 2]\ntype = "
       "\"float\"\n",
       "a.toml:6: scene.raw.type: voxel type 'float': expected uint8, uint16, int16 or float32"},
      {"[scene]\nvolume = \"raw\"\n[scene.raw]\nfile = \"v.raw\"\ndims = [2, 2, 2]\nspacing = "
       "[1, 0, 1]\n",
       "a.toml:6: scene.raw.spacing: expected [sx, sy, sz] of positive numbers"},
      {"[scene]\nvolume = \"nrrd\"\nrescale = [0, 5]\n[scene.nrrd]\nfile = \"v.nrrd\"\n",
       "a.toml:3: scene.rescale: expected [slope, intercept]"},
      {"[scene]\nvolume = \"nrrd\"\nrescale = [1]\n[scene.nrrd]\nfile = \"v.nrrd\"\n",
       "a.toml:3: scene.rescale: expected [slope, intercept]"},
      {"[scene]\nvolume = \"belly\"\nrescale = [1, -1024]\n",
       "a.toml:3: scene.rescale: only for volumes from files"},
      {"[scene]\nvolume = \"metaimage\"\n", "scene.metaimage: missing table [scene.metaimage]"},
      {"[scene]\nvolume = \"nrrd\"\n[scene.metaimage]\nfile = \"v.mha\"\n",
       "a.toml:3: scene.metaimage: only for volume = \"metaimage\""},
      {"[scene]\nvolume = \"metaimage\"\n[scene.metaimage]\nfile = \"v.mha\"\nbogus = 2\n",
       "a.toml:5: scene.metaimage.bogus: unknown key"},
      {"[scene]\nvolume = \"belly\"\n[scene.transfer_function]\nunits = \"kelvin\"\npoints = "
       "[[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]\n",
       "a.toml:4: scene.transfer_function.units: 'kelvin': expected \"normalised\""},
      {"[scene]\nvolume = \"belly\"\n[scene.transfer_function]\npoints = [[-1000, 0, 0, 0, 0], "
       "[1000, 1, 1, 1, 1]]\n",
       "scene.transfer_function.points: transfer function point 0: a normalised value must be in "
       "[0, 1]"},
      {"[scene]\nvolume = \"belly\"\n[scene.transfer_function]\npoints = [[0.5, 0, 0, 0, 0], [0.2, "
       "1, 1, 1, 1]]\n",
       "scene.transfer_function.points: transfer function point 1: values must increase"},
      {"[scene]\nvolume = \"belly\"\n[scene.transfer_function]\npoints = [[0, 0, 0, 0, 0], [1, 2, "
       "1, 1, 1]]\n",
       "must all be in [0, 1]"},
      {"[scene]\nvolume = \"belly\"\nelevation_deg = 90\n",
       "scene.elevation_deg: expected a number in (-90, 90)"},
      {"[scene]\nvolume = \"belly\"\nview_path = \"spiral\"\n",
       "a.toml:3: scene.view_path: 'spiral': expected \"orbit\""},
      {"[scene]\nvolume = \"belly\"\nview_path = \"elevation\"\n",
       "scene.elevation_to_deg: missing"},
      {"[scene]\nvolume = \"belly\"\nelevation_to_deg = 30\n",
       "a.toml:3: scene.elevation_to_deg: only with view_path = \"elevation\""},
      {"[scene]\nvolume = \"belly\"\nview_path = \"elevation\"\nelevation_to_deg = -95\n",
       "a.toml:4: scene.elevation_to_deg: expected a number in (-90, 90)"},
      {"[scene]\nvolume = \"belly\"\ntilt_deg = 200\n",
       "a.toml:3: scene.tilt_deg: expected a camera roll in [-180, 180] degrees"},
      {"[scene]\nvolume = \"belly\"\n[run]\nsurf_precision_s = 1e-3\n",
       "a.toml:4: run.surf_precision_s: expected SimGrid's clock precision in (0, 1e-6]"},
      {"[scene]\nvolume = \"belly\"\n[run]\nmaxmin_precision = -1\n",
       "a.toml:4: run.maxmin_precision: expected SimGrid's sharing precision in (0, 1]"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const std::string path = dir.write("a.toml", c.text);
    REQUIRE_THROWS_WITH(load_scenario(path), Contains(c.expect));
  }
  REQUIRE_THROWS_WITH(load_scenario(dir.file("missing.toml")),
                      Contains("missing.toml: no such scenario file"));
}

TEST_CASE("a calibration's network override applies to its own platform only",
          "[scenario][platform]") {
  const Scenario s = load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/table2.toml");
  const MachineSpec myri = resolve_machine(s, {});
  RunOverrides fe;
  fe.platform = "fastethernet";
  const MachineSpec eth = resolve_machine(s, fe);
  const std::string platforms = std::string(SORTLAST_SOURCE_DIR) + "/platforms/";
  REQUIRE(eth.platform.name == "fastethernet");
  // fastethernet's own numbers, untouched by the Myrinet calibration's override
  REQUIRE(eth.platform.bandwidth_Bps ==
          number_value(platforms + "fastethernet.toml", "network", "bandwidth_Bps"));
  REQUIRE(eth.platform.latency_s ==
          number_value(platforms + "fastethernet.toml", "network", "latency_s"));
  REQUIRE(eth.calibration.costs.copy_per_pixel == myri.calibration.costs.copy_per_pixel);
  // the shipped calibration (table2.toml's platform's) carries a network override for
  // myrinet2000: it must be there, and it replaces the platform file's prior
  const std::string calibration = platforms + "piii-1ghz.toml";
  REQUIRE(text_value(calibration, "network_override", "platform") == "myrinet2000");
  REQUIRE(myri.calibration.network.has_value());
  const double fitted = number_value(calibration, "network_override", "bandwidth_Bps");
  REQUIRE(myri.platform.bandwidth_Bps == fitted);
  REQUIRE(myri.platform.latency_s == number_value(calibration, "network_override", "latency_s"));
  REQUIRE(fitted != number_value(platforms + "myrinet2000.toml", "network", "bandwidth_Bps"));
  RunOverrides bad_model;
  bad_model.model = "NS9";
  REQUIRE_THROWS_WITH(resolve_machine(s, bad_model), Contains("network model 'NS9'"));
}

TEST_CASE("a reference table keeps its rows in the file's order", "[scenario]") {
  const sortlast::app::ReferenceTable t =
      sortlast::app::load_reference(SORTLAST_SOURCE_DIR "/scenarios/reference/table2.toml");
  // the study's Table 2 order, which is not alphabetical (BSLC comes before BSLBR)
  REQUIRE(t.order ==
          std::vector<std::string>{"BS", "BSBRC", "BSLC", "BSLBR", "BSLBRC", "BSLMBR", "BSLMBRC"});
  const std::string file = SORTLAST_SOURCE_DIR "/scenarios/reference/table2.toml";
  REQUIRE(t.n == static_cast<int>(number_value(file, "", "n")));
  // every number of every row is the file's, by a line scan of its inline tables
  for (const std::string& name : t.order) {
    INFO(name);
    const ReferenceRow& row = t.rows.at(name);
    REQUIRE(row.cpy == number_value(file, "rows", "cpy", name));
    REQUIRE(row.syn == number_value(file, "rows", "syn", name));
    REQUIRE(row.com == number_value(file, "rows", "com", name));
    REQUIRE(row.cal == number_value(file, "rows", "cal", name));
    REQUIRE(row.fin == number_value(file, "rows", "fin", name));
    REQUIRE(row.all == number_value(file, "rows", "all", name));
  }
}
