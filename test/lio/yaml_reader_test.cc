#include "lio/yaml_reader.h"

#include <gtest/gtest.h>

namespace ealio::lio {
namespace {

TEST(YamlReader, ReadsTypedValuesAtDottedKeys) {
  YamlReader r("a:\n  b: 3\n  c: 2.5\n  d: [1, 2, 3]\nname: x\nflag: true\n", "t.yaml");
  int b = 0;
  double c = 0;
  Eigen::Vector3d d;
  std::string name;
  bool flag = false;
  EXPECT_TRUE(r.Read("a.b", &b));
  EXPECT_TRUE(r.Read("a.c", &c));
  EXPECT_TRUE(r.Read("a.d", &d));
  EXPECT_TRUE(r.Read("name", &name));
  EXPECT_TRUE(r.Read("flag", &flag));
  EXPECT_EQ(b, 3);
  EXPECT_DOUBLE_EQ(c, 2.5);
  EXPECT_EQ(d, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(name, "x");
  EXPECT_TRUE(flag);
  EXPECT_NO_THROW(r.CheckAllKeysUsed());
}

TEST(YamlReader, MissingOptionalKeyKeepsDefault) {
  YamlReader r("a: 1\n", "t.yaml");
  double v = 7.0;
  EXPECT_FALSE(r.Read("b.c", &v));
  EXPECT_EQ(v, 7.0);
  EXPECT_FALSE(r.Has("b"));
}

TEST(YamlReader, UnknownKeyIsAnErrorNamingKeyAndFile) {
  YamlReader r("a:\n  b: 1\n  typo: 2\n", "cfg.yaml");
  int b = 0;
  r.Read("a.b", &b);
  try {
    r.CheckAllKeysUsed();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a.typo"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cfg.yaml"), std::string::npos);
  }
}

TEST(YamlReader, WrongTypeIsAnError) {
  YamlReader r("a: hello\nv: [1, 2]\n", "cfg.yaml");
  int a = 0;
  Eigen::Vector3d v;
  EXPECT_THROW(r.Read("a", &a), ConfigError);
  EXPECT_THROW(r.Read("v", &v), ConfigError);
}

TEST(YamlReader, RequiredAndChoices) {
  YamlReader r("mode: fast\n", "cfg.yaml");
  int x = 0;
  std::string mode;
  EXPECT_THROW(r.Require("x", &x), ConfigError);
  EXPECT_THROW(r.ReadChoice("mode", {"baseline", "angle", "full"}, &mode), ConfigError);
}

TEST(YamlReader, MissingFileAndBadYamlAreErrors) {
  EXPECT_THROW(YamlReader("/nonexistent/ealio.yaml"), ConfigError);
  EXPECT_THROW(YamlReader("a: [1, 2\n", "bad.yaml"), ConfigError);
}

}  // namespace
}  // namespace ealio::lio
