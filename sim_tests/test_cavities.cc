// Objects resting inside cavities: kcbp must find the geometric rest position (within 1 mm) and
// MuJoCo's hull collision must not (it fills every cavity).
#include <cmath>

#include <gtest/gtest.h>

#include "fixture.h"
#include "reference.h"

namespace kcbp::sim {
namespace {

constexpr double kRestTolerance = 1e-3;  // metres: the "within 1 mm"

using CavityTest = MujocoTest;

// ball_torus.xml: the torus (R 0.1, tube 0.04) sits at z 0.04, the ball has r 0.08.
constexpr double kTorusZ = 0.04, kMajor = 0.1, kTube = 0.04, kBall = 0.08;
double TorusRestZ() { return kTorusZ + std::sqrt((kTube + kBall) * (kTube + kBall) - kMajor * kMajor); }

TEST_F(CavityTest, BallRestsInTorusHoleAtGeometricAnswer) {
  auto [m, d] = LoadAndRun("ball_torus.xml", 2.0);
  ASSERT_TRUE(m);
  const mjtNum* ball = BodyPos(m.get(), d.get(), "ball");
  EXPECT_NEAR(ball[2], TorusRestZ(), kRestTolerance);
  EXPECT_NEAR(std::hypot(ball[0], ball[1]), 0.0, kRestTolerance);
}

TEST_F(CavityTest, HullPutsBallOnTopOfTorus) {
  auto [m, d] = LoadAndRun("ball_torus.xml", Variant::kHull, 2.0);
  ASSERT_TRUE(m);
  // The hull's top face is at the tube's top (z 0.08): the ball stays a tube radius too high.
  EXPECT_GT(BodyPos(m.get(), d.get(), "ball")[2], TorusRestZ() + 0.04);
}

// Ten seconds in the torus: after the landing (which dips by the soft contact's impact
// penetration, under 2 cm) never below the geometric answer (no pass-through), and at rest no
// energy gain: the mean energy of the last second is not above that of the fourth.
TEST_F(CavityTest, BallInTorusNeverPassesThroughNorGainsEnergy) {
  ModelPtr m = Scene("ball_torus.xml");
  ASSERT_TRUE(m);
  m->opt.enableflags |= mjENBL_ENERGY;
  DataPtr d(mj_makeData(m.get()));
  int ball = BodyId(m.get(), "ball");
  double lowest_landing = 1e9, lowest_after = 1e9, early = 0, late = 0, max_kinetic = 0;
  int n_early = 0, n_late = 0;
  while (d->time < 10.0) {
    mj_step(m.get(), d.get());
    double z = d->xpos[3 * ball + 2], energy = d->energy[0] + d->energy[1];
    (d->time < 1.0 ? lowest_landing : lowest_after) = std::min(d->time < 1.0 ? lowest_landing : lowest_after, z);
    if (d->time >= 3.0 && d->time < 4.0) { early += energy; ++n_early; }
    if (d->time >= 9.0) { late += energy; ++n_late; }
    if (d->time >= 3.0) max_kinetic = std::max(max_kinetic, d->energy[1]);
  }
  EXPECT_GT(lowest_landing, TorusRestZ() - 0.02);
  EXPECT_GT(lowest_after, TorusRestZ() - kRestTolerance);
  ASSERT_GT(n_early, 0);
  ASSERT_GT(n_late, 0);
  // 2e-6 J is 1 um of height for this 0.2 kg ball.
  EXPECT_LT(late / n_late - early / n_early, 2e-6);
  EXPECT_LT(max_kinetic, 1e-5);
}

// The ball of ball_torus.xml as a sphere primitive: a sphere-mesh pair, where MuJoCo takes one
// contact, which must stand for the whole ring. With the deepest point alone the ball was pushed
// from side to side: it rested 6.6 mm low, rocking at up to 0.3 rad/s.
TEST_F(CavityTest, SpherePrimitiveRestsInTorusHoleOnOneContact) {
  std::string xml = SceneText("ball_torus.xml"), error;
  const std::string mesh_ball = "type=\"mesh\" mesh=\"ball\"";
  ASSERT_NE(xml.find(mesh_ball), std::string::npos);
  xml.replace(xml.find(mesh_ball), mesh_ball.size(), "type=\"sphere\" size=\"0.08\"");
  ModelPtr m = LoadXmlString(xml, &error);
  ASSERT_TRUE(m) << error;
  DataPtr d(mj_makeData(m.get()));
  Run(m.get(), d.get(), 2.0);
  double fastest = 0;
  int most_contacts = 0;
  while (d->time < 2.5) {
    mj_step(m.get(), d.get());
    for (int i = 0; i < 6; ++i) fastest = std::max(fastest, std::fabs(d->qvel[i]));
    most_contacts = std::max(most_contacts, d->ncon);
  }
  const mjtNum* ball = BodyPos(m.get(), d.get(), "ball");
  EXPECT_NEAR(ball[2], TorusRestZ(), kRestTolerance);
  EXPECT_NEAR(std::hypot(ball[0], ball[1]), 0.0, kRestTolerance);
  EXPECT_EQ(most_contacts, 1);  // MuJoCo's cap for the pair
  EXPECT_LT(fastest, 1e-3) << "still moving (m/s or rad/s) half a second after resting";
}

// A sphere primitive (sphere-mesh pair, one contact) on the bowl's smooth inner bottom.
TEST_F(CavityTest, BallRestsOnBowlBottomAtGeometricAnswer) {
  auto [m, d] = LoadAndRun("ball_bowl.xml", 2.0);
  ASSERT_TRUE(m);
  Vec3 ball = {BodyPos(m.get(), d.get(), "ball")[0], BodyPos(m.get(), d.get(), "ball")[1],
               BodyPos(m.get(), d.get(), "ball")[2]};
  double r = m->geom_size[3 * GeomId(m.get(), "ball")];
  std::vector<Triangle> bowl = WorldTriangles(m.get(), d.get(), GeomId(m.get(), "bowl"));
  // Touching here, and no lower resting place within 5 mm around.
  double here = RestHeight(bowl, ball[0], ball[1], r, 0.2);
  EXPECT_NEAR(ball[2], here, kRestTolerance);
  double lowest = here;
  for (int i = -2; i <= 2; ++i) {
    for (int j = -2; j <= 2; ++j) {
      lowest = std::min(lowest, RestHeight(bowl, ball[0] + 0.0025 * i, ball[1] + 0.0025 * j, r, 0.2));
    }
  }
  EXPECT_LT(ball[2] - lowest, kRestTolerance);
  // And inside the cavity: below the rim (z 0.0766).
  EXPECT_LT(ball[2] + r, 0.0766);
}

TEST_F(CavityTest, HullPutsBallOnBowlLid) {
  auto [m, d] = LoadAndRun("ball_bowl.xml", Variant::kHull, 2.0);
  ASSERT_TRUE(m);
  // The hull closes the bowl at its rim: the ball's bottom stays at or above the rim.
  double r = m->geom_size[3 * GeomId(m.get(), "ball")];
  EXPECT_GT(BodyPos(m.get(), d.get(), "ball")[2] - r, 0.0766 - 2e-3);
}

// The mug hangs upside down on the peg by its inner floor: the gap between the peg's top and the
// floor above it (a ray up the peg's axis from inside the cavity) is zero within 1 mm.
double FloorGapAbovePeg(const mjModel* m, const mjData* d) {
  std::vector<Triangle> mug = WorldTriangles(m, d, GeomId(m, "mug"));
  int peg = GeomId(m, "peg");
  double top = d->geom_xpos[3 * peg + 2] + m->geom_size[3 * peg + 1];
  Vec3 origin = {d->geom_xpos[3 * peg], d->geom_xpos[3 * peg + 1], top - 0.03};
  return origin[2] + RayHit(mug, origin, {0, 0, 1}) - top;
}

TEST_F(CavityTest, MugHangsOnPegByItsInnerFloor) {
  auto [m, d] = LoadAndRun("mug_peg.xml", 2.0);
  ASSERT_TRUE(m);
  EXPECT_NEAR(FloorGapAbovePeg(m.get(), d.get()), 0.0, kRestTolerance);
  EXPECT_LT(BodyPos(m.get(), d.get(), "mug")[2], 0.1);
}

TEST_F(CavityTest, HullStopsMugOnPegTop) {
  auto [m, d] = LoadAndRun("mug_peg.xml", Variant::kHull, 2.0);
  ASSERT_TRUE(m);
  // On the hull the mug either balances on its rim plane (gap ~0.09) or topples off the peg (no
  // floor above the peg at all): never on its inner floor.
  EXPECT_GT(std::fabs(FloorGapAbovePeg(m.get(), d.get())), 0.01);
}

}  // namespace
}  // namespace kcbp::sim
