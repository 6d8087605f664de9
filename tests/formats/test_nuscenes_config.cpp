// configs/import.yaml and the defaults in formats/import_config.hpp agree; bad
// configs are errors naming file, line and key.
#include <gtest/gtest.h>

#include "formats/import_config.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

TEST(ImportConfig, ShippedFileEqualsTheBuiltInDefaults) {
  const ImportConfig file = load_import_config(test::source_dir() + "/configs/import.yaml");
  EXPECT_EQ(dump_json(import_config_to_json(file)), dump_json(import_config_to_json(ImportConfig{})));
}

TEST(ImportConfig, EgoFootprintDefaultsToTheNuScenesCar) {
  const ImportConfig c;
  EXPECT_EQ(c.nuscenes.ego_length, 4.084);
  EXPECT_EQ(c.nuscenes.ego_width, 1.730);
}

TEST(ImportConfig, ValuesAreRead) {
  const ImportConfig c = import_config_from_yaml(
      "nuscenes:\n  ego:\n    length: 4.5\n  held_out:\n    seed: 3\ncsv:\n  columns:\n    agent: id\n  types: [car]\n",
      "t.yaml");
  EXPECT_EQ(c.nuscenes.ego_length, 4.5);
  EXPECT_EQ(c.nuscenes.held_out_seed, 3);
  EXPECT_EQ(c.csv.columns.agent, "id");
  EXPECT_EQ(c.csv.types, std::vector<std::string>{"car"});
}

TEST(ImportConfig, UnknownKeyNamesFileLineAndPath) {
  try {
    import_config_from_yaml("nuscenes:\n  ego:\n    lenght: 4.5\n", "t.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nuscenes.ego.lenght"), std::string::npos) << e.what();
  }
}

TEST(ImportConfig, InvalidValuesAreRejected) {
  EXPECT_THROW(import_config_from_yaml("nuscenes:\n  held_out:\n    fraction: 1.5\n", "t.yaml"), InputError);
  EXPECT_THROW(import_config_from_yaml("csv:\n  time_unit: minutes\n", "t.yaml"), InputError);
  EXPECT_THROW(import_config_from_yaml("csv:\n  columns:\n    x: \"\"\n", "t.yaml"), InputError);
}

TEST(ImportConfig, ColumnMappingRejectsUnknownQuantities) {
  CsvColumns c;
  EXPECT_THROW(apply_column_mapping(c, "speedy=v", "--columns"), InputError);
  EXPECT_THROW(apply_column_mapping(c, "agent", "--columns"), InputError);
  apply_column_mapping(c, "agent=id,speed=v", "--columns");
  EXPECT_EQ(c.agent, "id");
  EXPECT_EQ(c.speed, "v");
}

}  // namespace
}  // namespace trajfuse
