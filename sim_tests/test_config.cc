// Config keys: defaults load, every bad value is a compile error naming instance, key and value.
#include <string>

#include <gtest/gtest.h>

#include "fixture.h"
#include "inline_models.h"

namespace kcbp::sim {
namespace {

using ConfigTest = MujocoTest;

std::string CompileError(const std::string& xml) {
  std::string error;
  ModelPtr m = LoadXmlString(xml, &error);
  return m ? "" : error;
}

TEST_F(ConfigTest, DefaultsLoad) {
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(), &error);
  EXPECT_TRUE(m) << error;
}

TEST_F(ConfigTest, EveryKeyAcceptsAGoodValue) {
  std::string error;
  ModelPtr m = LoadXmlString(TorusBallXml(R"(
      <config key="k" value="14"/> <config key="keep" value="3"/> <config key="grid" value="8"/>
      <config key="leaf" value="6"/> <config key="backend" value="cpu"/> <config key="gl" value="auto"/>
      <config key="maxcontact" value="2"/> <config key="vis_depth" value="3"/>
      <config key="vis_geom" value="1"/> <config key="verbose" value="0"/> <config key="memory" value="true"/>
      <config key="persist" value="1e-4"/> <config key="plane" value="mujoco"/> <config key="track" value="1e-3"/>)"),
                             &error);
  EXPECT_TRUE(m) << error;
}

struct BadValue {
  const char* key;
  const char* value;
  const char* must;
};

class BadConfigTest : public MujocoTest, public ::testing::WithParamInterface<BadValue> {};

TEST_P(BadConfigTest, FailsAtLoadNamingInstanceKeyAndValue) {
  const BadValue& bad = GetParam();
  std::string error = CompileError(TorusBallXml(std::string("<config key=\"") + bad.key +
                                                "\" value=\"" + bad.value + "\"/>"));
  std::string expected = std::string("kcbp.collision instance 'kcbp': config '") + bad.key +
                         "' must be " + bad.must + ", got '" + bad.value + "'";
  EXPECT_NE(error.find(expected), std::string::npos) << "error was: " << error;
}

INSTANTIATE_TEST_SUITE_P(
    Keys, BadConfigTest,
    ::testing::Values(BadValue{"k", "abc", "an integer in [4, 1024]"},
                      BadValue{"k", "3", "an integer in [4, 1024]"},
                      BadValue{"k", "26.5", "an integer in [4, 1024]"},
                      BadValue{"keep", "27", "an integer in [0, 26] or -1"},
                      BadValue{"grid", "0", "an integer in [1, 1000]"},
                      BadValue{"leaf", "65", "an integer in [1, 64]"},
                      BadValue{"backend", "cuda", "one of auto, cpu, gl-zbuffer, gl-pingpong, gl-compute"},
                      BadValue{"gl", "glx", "one of auto, egl, osmesa"},
                      BadValue{"maxcontact", "-2", "an integer in [1, 64] or 0"},
                      BadValue{"vis_depth", "x", "an integer in [0, 64] or -1"},
                      BadValue{"verbose", "yes", "one of 0, 1, true, false"},
                      BadValue{"convex", "hull", "one of mujoco, kcbp"},
                      BadValue{"coherence", "on", "one of 0, 1, true, false"},
                      BadValue{"quality", "best", "one of low, medium, high"},
                      BadValue{"memory", "maybe", "one of 0, 1, true, false"},
                      BadValue{"persist", "abc", "a number in [0, 0.01]"},
                      BadValue{"persist", "-1e-5", "a number in [0, 0.01]"},
                      BadValue{"persist", "0.1", "a number in [0, 0.01]"},
                      BadValue{"persist", "nan", "a number in [0, 0.01]"},
                      BadValue{"persist", "1e-5x", "a number in [0, 0.01]"},
                      BadValue{"plane", "exact", "one of kcbp, mujoco"},
                      BadValue{"track", "-1e-4", "a number in [0, 0.01]"},
                      BadValue{"track", "inf", "a number in [0, 0.01]"},
                      BadValue{"track", "2e-4m", "a number in [0, 0.01]"}));

TEST_F(ConfigTest, UnknownKeyIsMujocosCompileError) {
  EXPECT_NE(CompileError(TorusBallXml(R"(<config key="kk" value="1"/>)")), "");
}

TEST_F(ConfigTest, SdfGeomWithKcbpIsRejected) {
  std::string error = CompileError(TorusBallXml(
      "", R"(<body pos="0 1 1"><freejoint/><geom name="sdfball" type="sdf" mesh="ball"><plugin instance="kcbp"/></geom></body>)"));
  EXPECT_NE(error.find("geom 'sdfball' (mesh 'ball') has type=\"sdf\""), std::string::npos) << error;
}

}  // namespace
}  // namespace kcbp::sim
