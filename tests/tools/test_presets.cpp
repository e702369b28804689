// Clinical transfer-function presets in Hounsfield units: what each makes visible, and how a
// scenario names one.
#include "scene/transfer_function.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <catch2/catch.hpp>

using namespace sortlast;
using namespace sortlast::app;
using Catch::Matchers::Contains;
using sortlast::testing::TempDir;

namespace {
float alpha(const std::string& preset, float hu) {
  return transfer_function_preset(preset).at(hu).alpha;
}
} // namespace

TEST_CASE("every preset is in HU and leaves air and lung clear", "[presets]") {
  REQUIRE(transfer_function_preset_names().size() == 4);
  for (const std::string& name : transfer_function_preset_names()) {
    INFO(name);
    const TransferFunction tf = transfer_function_preset(name);
    REQUIRE(tf.units() == TfUnits::Value);
    REQUIRE(tf.at(-1000.0f).alpha == 0.0f); // air
    REQUIRE(tf.at(-850.0f).alpha == 0.0f);  // lung
    REQUIRE(tf.at(1200.0f).alpha >= 0.4f);  // cortical bone is dense in all four
  }
}

TEST_CASE("ct-bone shows bone only", "[presets]") {
  REQUIRE(alpha("ct-bone", 1200.0f) >= 0.6f); // cortical bone opaque
  REQUIRE(alpha("ct-bone", 300.0f) == 0.0f);  // contrast blood clear
  REQUIRE(alpha("ct-bone", 50.0f) == 0.0f);   // soft tissue clear
  REQUIRE(alpha("ct-bone", -100.0f) == 0.0f); // fat clear
}

TEST_CASE("ct-vessels-bone shows contrast blood and bone and not soft tissue", "[presets]") {
  REQUIRE(alpha("ct-vessels-bone", 280.0f) > 0.5f);  // contrast-enhanced aorta
  REQUIRE(alpha("ct-vessels-bone", 200.0f) > 0.5f);  // portal vein
  REQUIRE(alpha("ct-vessels-bone", 1200.0f) > 0.6f); // bone
  REQUIRE(alpha("ct-vessels-bone", 60.0f) == 0.0f);  // liver, muscle
  REQUIRE(alpha("ct-vessels-bone", 130.0f) == 0.0f); // just below the vessel threshold
}

TEST_CASE("ct-abdomen clears fat and gas and keeps organs translucent", "[presets]") {
  CHECK(alpha("ct-abdomen", -1000.0f) == 0.0f); // bowel gas
  CHECK(alpha("ct-abdomen", -100.0f) == 0.0f);  // subcutaneous and visceral fat
  CHECK(alpha("ct-abdomen", -40.0f) == 0.0f);   // the fat range's upper end
  const float liver = alpha("ct-abdomen", 55.0f);
  CHECK(liver > 0.0f);
  CHECK(liver < 0.01f);                               // 30 cm of organs stays translucent
  CHECK(alpha("ct-abdomen", 250.0f) > 10.0f * liver); // contrast vessels stand out
  // fat is where it differs from ct-soft-tissue, which keeps fat faintly visible
  CHECK(alpha("ct-soft-tissue", -100.0f) > 0.0f);
}

TEST_CASE("ct-soft-tissue keeps the skin translucent", "[presets]") {
  const float skin = alpha("ct-soft-tissue", 40.0f);
  REQUIRE(skin > 0.0f);
  REQUIRE(skin < 0.01f); // a 1 cm skin-and-muscle layer lets most light through
  REQUIRE(1.0f - std::pow(1.0f - skin, 10.0f) < 0.1f);
  REQUIRE(alpha("ct-soft-tissue", -100.0f) < 0.001f); // fat nearly clear
  REQUIRE(alpha("ct-soft-tissue", 280.0f) > 0.1f);    // contrast vessels stand out
  REQUIRE(alpha("ct-soft-tissue", 280.0f) > 20.0f * skin);
}

TEST_CASE("a preset classifies phantom voxels stored as HU + 1024", "[presets]") {
  const ClassificationTable table(transfer_function_preset("ct-vessels-bone"), 1.0f, 4095.0f,
                                  kCtStorageToHu);
  auto stored = [](float hu) { return (hu + 1024.0f) / 4095.0f; };
  REQUIRE(table.lookup(stored(-1000.0f)).a == 0.0f);
  REQUIRE(table.lookup(stored(60.0f)).a == 0.0f);
  REQUIRE(table.lookup(stored(280.0f)).a > 0.5f);
  REQUIRE(table.lookup(stored(1200.0f)).a > 0.6f);
}

TEST_CASE("an unknown preset name is an error listing the valid ones", "[presets]") {
  REQUIRE_THROWS_WITH(transfer_function_preset("ct-lung"),
                      Contains("unknown transfer function preset 'ct-lung'") &&
                          Contains("ct-bone, ct-vessels-bone, ct-soft-tissue, ct-abdomen"));
}

TEST_CASE("scenarios name a preset as a string or give points", "[presets]") {
  const TempDir dir("presets");
  const Scenario s = load_scenario(
      dir.write("a.toml", "[scene]\nvolume = \"belly\"\ntransfer_function = \"ct-bone\"\n"));
  REQUIRE(s.scene.tf_preset == "ct-bone");
  REQUIRE(s.scene.tf_units == TfUnits::Value);
  REQUIRE(s.scene.transfer_function.size() == transfer_function_preset("ct-bone").points().size());
  REQUIRE(s.scene.transfer_function[2].value == 700.0f);

  const Scenario t = load_scenario(
      dir.write("b.toml", "[scene]\nvolume = \"belly\"\n[scene.transfer_function]\nunits = "
                          "\"hu\"\npoints = [[-1000, 0, 0, 0, 0], [1000, 1, 1, 1, 0.5]]\n"));
  REQUIRE(t.scene.tf_preset.empty());
  REQUIRE(t.scene.transfer_function.size() == 2);
  REQUIRE(t.scene.transfer_function[1].alpha == 0.5f);

  REQUIRE_THROWS_WITH(
      load_scenario(dir.write("c.toml", "[scene]\nvolume = \"belly\"\n\ntransfer_function = "
                                        "\"ct-lung\"\n")),
      Contains("c.toml:4: scene.transfer_function: unknown transfer function preset "
               "'ct-lung': expected one of ct-bone, ct-vessels-bone, ct-soft-tissue, ct-abdomen"));
  REQUIRE_THROWS_WITH(
      load_scenario(dir.write("d.toml", "[scene]\nvolume = \"belly\"\ntransfer_function = 3\n")),
      Contains("d.toml:3: scene.transfer_function: expected a preset name"));
}

TEST_CASE("the preset is part of the subimage cache key", "[presets]") {
  const TempDir dir("presets-key");
  auto key = [&](const std::string& tf) {
    const Scenario s = load_scenario(
        dir.write("k.toml", "[scene]\nvolume = \"belly\"\nsize = [16, 16, 20]\n" + tf));
    SceneRenderer r(s.scene, {false, dir.file("cache")});
    return r.cache_key(8, 0);
  };
  const std::string bone = key("transfer_function = \"ct-bone\"\n");
  const std::string vessels = key("transfer_function = \"ct-vessels-bone\"\n");
  const std::string deflt = key("");
  REQUIRE_THAT(bone, Contains("\"transfer_function_preset\":\"ct-bone\""));
  REQUIRE(bone != vessels);
  // without a preset the key has no preset entry, so every existing cache entry stays valid
  REQUIRE(deflt.find("transfer_function_preset") == std::string::npos);
}

TEST_CASE("the textured phantom scenarios use the vessels preset", "[presets]") {
  for (const char* name : {"belly-v3", "skull-v3"}) {
    const Scenario s =
        load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/" + name + ".toml");
    REQUIRE(s.scene.volume == name);
    REQUIRE(s.scene.tf_preset == "ct-vessels-bone");
    REQUIRE(s.scene.sweep.views == 12);
  }
  // the chest's 8-bit window is mapped back to approximate HU for the presets
  const Scenario chest =
      load_scenario(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/chest-ct.toml");
  REQUIRE(chest.scene.rescale);
  REQUIRE(chest.scene.rescale->slope == 2.0);
}
