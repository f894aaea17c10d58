// What kcbp writes into MuJoCo's contact list: at most the cap, only owned pairs, margin honoured;
// and what its visualise callback adds to a scene.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fixture.h"
#include "inline_models.h"

namespace kcbp::sim {
namespace {

using ContactTest = MujocoTest;

// Ball mesh on the torus: a mesh-mesh pair whose ring-shaped contact offers many points.
ModelPtr TorusBall(const std::string& config, std::string* error) { return LoadXmlString(TorusBallXml(config), error); }

int ContactsBetween(const mjModel* m, const mjData* d, int g1, int g2) {
  int n = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    n += (c.geom[0] == g1 && c.geom[1] == g2) || (c.geom[0] == g2 && c.geom[1] == g1);
  }
  return n;
}

TEST_F(ContactTest, PairNeverExceedsMujocoCapNorMaxcontact) {
  for (const char* maxcontact : {"0", "2", "64"}) {
    std::string error;
    ModelPtr m = TorusBall(std::string("<config key=\"maxcontact\" value=\"") + maxcontact + "\"/>", &error);
    ASSERT_TRUE(m) << error;
    DataPtr d(mj_makeData(m.get()));
    int ball = GeomId(m.get(), "ball"), torus = GeomId(m.get(), "torus");
    int cap = mj_maxContact(m.get(), torus, ball, 0);
    if (std::string(maxcontact) == "2") cap = std::min(cap, 2);
    int most = 0;
    for (int i = 0; i < 600; ++i) {
      mj_step(m.get(), d.get());
      most = std::max(most, ContactsBetween(m.get(), d.get(), ball, torus));
    }
    EXPECT_LE(most, cap) << "maxcontact " << maxcontact;
    EXPECT_GE(most, std::min(cap, 3)) << "a ball in a ring touches it in more than one place";
  }
}

TEST_F(ContactTest, MarginReportsContactsBeforeTouching) {
  for (double margin : {0.0, 0.01}) {
    std::string error;
    std::string xml = TorusBallXml();
    if (margin > 0) xml.replace(xml.find("name=\"ball\" type"), 4, "margin=\"0.005\" name");  // 2 x 0.005 per pair
    ModelPtr m = LoadXmlString(xml, &error);
    ASSERT_TRUE(m) << error;
    DataPtr d(mj_makeData(m.get()));
    // The ball on the axis, 5 mm above its resting height, not moving.
    d->qpos[0] = d->qpos[1] = 0;
    d->qpos[2] = 0.04 + std::sqrt(0.12 * 0.12 - 0.1 * 0.1) + 0.005;
    mj_forward(m.get(), d.get());
    int n = ContactsBetween(m.get(), d.get(), GeomId(m.get(), "ball"), GeomId(m.get(), "torus"));
    if (margin == 0) {
      EXPECT_EQ(n, 0);
    } else {
      ASSERT_GT(n, 0);
      for (int i = 0; i < d->ncon; ++i) {
        EXPECT_GT(d->contact[i].dist, 0.0);
        EXPECT_LE(d->contact[i].dist, margin);
        // Surface gap of ball and tube: |centre - tube circle| - (tube + ball radius). Both meshes
        // are inscribed in their shapes, which only widens it: by up to 1 mm for the 162-vertex
        // ball, 0.3 mm for the 32 x 32 torus.
        double gap = std::hypot(0.1, std::sqrt(0.12 * 0.12 - 0.1 * 0.1) + 0.005) - 0.12;
        EXPECT_GT(d->contact[i].dist, gap - 0.3e-3);
        EXPECT_LT(d->contact[i].dist, gap + 2e-3);
      }
    }
  }
}

TEST_F(ContactTest, NormalPointsFromFirstGeomToSecond) {
  std::string error;
  // A sphere primitive resting on the torus: a primitive-mesh pair, where kcbp swaps roles.
  std::string xml = TorusBallXml();
  const std::string mesh_ball = "name=\"ball\" type=\"mesh\" mesh=\"ball\"";
  xml.replace(xml.find(mesh_ball), mesh_ball.size(), "name=\"ball\" type=\"sphere\" size=\"0.08\"");
  ModelPtr m = LoadXmlString(xml, &error);
  ASSERT_TRUE(m) << error;
  DataPtr d(mj_makeData(m.get()));
  Run(m.get(), d.get(), 0.6);
  int ball = GeomId(m.get(), "ball"), n = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.geom[1] != GeomId(m.get(), "torus") || c.geom[0] != ball) continue;
    ++n;
    // From the sphere (g1) towards the torus (g2): pointing down and away from the ball centre.
    double to_contact[3];
    for (int j = 0; j < 3; ++j) to_contact[j] = c.pos[j] - d->geom_xpos[3 * ball + j];
    EXPECT_GT(to_contact[0] * c.frame[0] + to_contact[1] * c.frame[1] + to_contact[2] * c.frame[2], 0.0);
  }
  EXPECT_GT(n, 0);
}

int DecorLines(const mjModel* m, mjData* d) {
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjv_makeScene(m, &scn, 20000);
  mjvOption opt;
  mjv_defaultOption(&opt);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
  int lines = 0;
  for (int i = 0; i < scn.ngeom; ++i) lines += scn.geoms[i].type == mjGEOM_LINE;
  mjv_freeScene(&scn);
  return lines;
}

TEST_F(ContactTest, VisualiseDrawsNodesOnlyWhenAsked) {
  std::string error;
  ModelPtr off = TorusBall("", &error), on = TorusBall("<config key=\"vis_depth\" value=\"2\"/>", &error);
  ASSERT_TRUE(off && on) << error;
  DataPtr doff(mj_makeData(off.get())), don(mj_makeData(on.get()));
  mj_forward(off.get(), doff.get());
  mj_forward(on.get(), don.get());
  EXPECT_EQ(DecorLines(off.get(), doff.get()), 0);
  // Depth 2: up to four nodes per mesh, each a polytope with a dozen or more edges.
  EXPECT_GE(DecorLines(on.get(), don.get()), 2 * 4 * 12);
}

}  // namespace
}  // namespace kcbp::sim
