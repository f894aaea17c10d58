// Assembly-like scenes: a peg through its hole, a nut on its bolt's thread, nested bowls.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "fixture.h"

namespace kcbp::sim {
namespace {

using AssemblyTest = MujocoTest;

// The peg's file spans z in [0, 0.05]: its body z is its bottom. The block is 8.992 mm tall.
constexpr double kBlockHeight = 0.008992;

TEST_F(AssemblyTest, PegSlidesThroughHoleToTheFloor) {
  auto [m, d] = LoadAndRun("peg_in_hole.xml", 1.0);
  ASSERT_TRUE(m);
  const mjtNum* peg = BodyPos(m.get(), d.get(), "peg");
  // Inserted the block's full depth: the bottom on the floor, within 1 mm.
  EXPECT_NEAR(peg[2], 0.0, 1e-3);
  EXPECT_NEAR(std::hypot(peg[0], peg[1]), 0.0, 1e-3);
}

TEST_F(AssemblyTest, HullKeepsPegOnTopOfBlock) {
  auto [m, d] = LoadAndRun("peg_in_hole.xml", Variant::kHull, 1.0);
  ASSERT_TRUE(m);
  EXPECT_GT(BodyPos(m.get(), d.get(), "peg")[2], kBlockHeight - 1e-3);
}

// The nut starts threaded, five pitches above its file position: the thread must hold it (it may
// settle onto the flanks by the thread's clearance, well under 1 mm) and keep it on the axis.
TEST_F(AssemblyTest, NutStaysOnBoltThread) {
  auto [m, d] = Load("nut_bolt.xml");
  ASSERT_TRUE(m);
  mj_forward(m.get(), d.get());
  const double z0 = BodyPos(m.get(), d.get(), "nut")[2];
  Run(m.get(), d.get(), 0.3);
  const mjtNum* nut = BodyPos(m.get(), d.get(), "nut");
  EXPECT_NEAR(nut[2], z0, 1e-3);
  EXPECT_LT(std::hypot(nut[0], nut[1]), 1e-3);
}

// Released five pitches up its thread, the nut drops onto its flanks and comes to rest centred
// on the bolt's axis and upright: its contact normal follows the overlap volume's gradient,
// whose deeper side weighs more, and persistence carries its one curved normal only briefly
// (contact_memory.cc). Measured at 1.5 s: 14 um off the axis, tilted 0.04 degrees, |qvel| 1e-4.
// Before both (the curve-length mean normal, carried over the whole tolerance) this test failed
// on all three: at 1.5 s the nut was still creeping, 199 um off the axis, tilted 0.77 degrees,
// |qvel| 5.5e-3 (it stopped at about 4.3 s, 190 um off and tilted 1 degree); with the gradient
// alone it was 25 um off and tilted 0.12 degrees but rocking at 4e-3.
TEST_F(AssemblyTest, NutComesToRestCentredOnItsBolt) {
  auto [m, d] = LoadAndRun("nut_bolt.xml", 1.5);
  ASSERT_TRUE(m);
  const mjtNum* nut = BodyPos(m.get(), d.get(), "nut");
  EXPECT_LT(std::hypot(nut[0], nut[1]), 50e-6) << "off the bolt's axis";
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "nut");
  const double tilt = std::acos(std::min(1.0, double(d->xmat[9 * body + 8]))) * 180 / M_PI;  // the nut's z axis against the world's
  EXPECT_LT(tilt, 0.2) << "degrees";
  double fastest = 0;
  for (int i = 0; i < m->nv; ++i) fastest = std::max(fastest, std::fabs(double(d->qvel[i])));
  EXPECT_LT(fastest, 1e-3);
}

// The same nut and bolt with every face of both files wound the other way (an exporter's inside-out
// mesh, which MuJoCo compiles as it is): kcbp turns them back and the nut moves as with the files
// as shipped. Not bit for bit: MuJoCo's own processing of the turned files differs in its last
// bits (the mesh frames by 2e-13 rad, vertices by 1e-10 m). Before, the inside-out threads pushed
// the nut 22 mm off its bolt.
TEST_F(AssemblyTest, InsideOutNutAndBoltHoldAsShipped) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("kcbp_inside_out_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string xml = SceneText("nut_bolt.xml");
  for (const char* name : {"factory_nut_m16.obj", "factory_bolt_m16.obj"}) {
    std::ifstream in(ModelsDir() + "/meshes/" + name);
    ASSERT_TRUE(in) << name;
    std::ofstream out(dir / name);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("f ", 0) == 0) {  // "f a b c" -> "f a c b"
        std::istringstream words(line.substr(2));
        std::string a, b, c;
        words >> a >> b >> c;
        line = "f " + a + " " + c + " " + b;
      }
      out << line << "\n";
    }
    const std::string attribute = std::string("file=\"") + name + "\"";
    const size_t at = xml.find(attribute);
    ASSERT_NE(at, std::string::npos) << name;
    xml.replace(at, attribute.size(), "file=\"" + (dir / name).string() + "\"");
  }
  std::string error;
  ModelPtr turned = LoadXmlString(xml, &error);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(turned) << error;
  ModelPtr shipped = Scene("nut_bolt.xml");
  ASSERT_TRUE(shipped);
  DataPtr d_turned(mj_makeData(turned.get())), d_shipped(mj_makeData(shipped.get()));
  std::vector<mjtNum> a, b;
  for (int i = 0; i < 300; ++i) {
    mj_step(turned.get(), d_turned.get()), mj_step(shipped.get(), d_shipped.get());
    a.insert(a.end(), d_turned->qpos, d_turned->qpos + turned->nq);
    b.insert(b.end(), d_shipped->qpos, d_shipped->qpos + shipped->nq);
  }
  double largest = 0;
  for (size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::fabs(a[i] - b[i]));
  EXPECT_LT(largest, 1e-6) << "the turned files' nut strays from the shipped files' by up to " << largest;
  EXPECT_LT(std::hypot(d_turned->qpos[0], d_turned->qpos[1]), 1e-3);
}

TEST_F(AssemblyTest, HullThrowsNutOffBolt) {
  auto [m, d] = Load("nut_bolt.xml", Variant::kHull);
  ASSERT_TRUE(m);
  mj_forward(m.get(), d.get());
  const double z0 = BodyPos(m.get(), d.get(), "nut")[2];
  Run(m.get(), d.get(), 0.5);
  const mjtNum* nut = BodyPos(m.get(), d.get(), "nut");
  // The hulls overlap at the start: the nut is pushed off its thread (up or sideways).
  EXPECT_GT(std::fabs(nut[2] - z0) + std::hypot(nut[0], nut[1]), 2e-3);
}

// Three bowls nest: each sits less than half a bowl height (0.0766) above the one below (the
// upper bowl's foot ring rests on the lower one's inner wall, about 0.03 up) and never inside it
// (positive rise); the hull stacks them a full height apart.
void BowlRises(const mjModel* m, const mjData* d, double rise[2]) {
  for (int i = 0; i < 2; ++i) {
    std::string lower = "bowl" + std::to_string(i), upper = "bowl" + std::to_string(i + 1);
    rise[i] = BodyPos(m, d, upper.c_str())[2] - BodyPos(m, d, lower.c_str())[2];
  }
}

// The stack's two rises after 2 s (NaN, which fails every comparison, where the scene did not compile).
std::array<double, 2> RisesAfterTwoSeconds(ModelPtr m) {
  std::array<double, 2> rise{NAN, NAN};
  if (!m) return rise;
  DataPtr d(mj_makeData(m.get()));
  while (d->time < 2.0) mj_step(m.get(), d.get());
  BowlRises(m.get(), d.get(), rise.data());
  return rise;
}

TEST_F(AssemblyTest, BowlsNest) {
  for (double r : RisesAfterTwoSeconds(Scene("bowl_stack.xml"))) {
    EXPECT_GT(r, 0.0);
    EXPECT_LT(r, 0.0766 / 2);
  }
}

TEST_F(AssemblyTest, HullStacksBowlsRimOnRim) {
  const std::array<double, 2> rise = RisesAfterTwoSeconds(Scene("bowl_stack.xml", Variant::kHull));
  EXPECT_GT(std::max(rise[0], rise[1]), 0.0766 / 2);
}

// Nested, the bowls come to rest: from 6 s to 10 s their mean kinetic energy stays under 5e-8 J
// and the last second holds no more energy than the sixth (within 1e-4 J: 50 um of height for one
// 0.2 kg bowl). Measured (gcc): a mean kinetic energy of 1.3e-8 J and a change of -2.5e-5 J with
// the contact memory's kept vertices and normals (mesh_contacts.cc); 1.5e-7 J and +3.3e-4 J
// before, when the upper bowl rocked on a vertex 0.9 mm deep that its contacts counted at some
// steps only, and the stack crept upwards.
TEST_F(AssemblyTest, NestedBowlsComeToRest) {
  ModelPtr m = Scene("bowl_stack.xml");
  ASSERT_TRUE(m);
  m->opt.enableflags |= mjENBL_ENERGY;
  DataPtr d(mj_makeData(m.get()));
  double kinetic = 0, sixth = 0, last = 0;
  int n_kinetic = 0, n_sixth = 0, n_last = 0;
  while (d->time < 10.0) {
    mj_step(m.get(), d.get());
    const double energy = d->energy[0] + d->energy[1];
    if (d->time >= 5.0 && d->time < 6.0) sixth += energy, ++n_sixth;
    if (d->time >= 9.0) last += energy, ++n_last;
    if (d->time >= 6.0) kinetic += d->energy[1], ++n_kinetic;
  }
  ASSERT_GT(n_sixth, 0);
  ASSERT_GT(n_last, 0);
  ASSERT_GT(n_kinetic, 0);
  EXPECT_LT(kinetic / n_kinetic, 5e-8);
  EXPECT_LT(last / n_last - sixth / n_sixth, 1e-4);
}

// The usual workaround, object_sim's 12-piece convex decomposition of the bowl, nests them only
// partly: its pieces are thicker than the bowl's wall, and each bowl rests 47 mm above the one
// below (measured), where kcbp's rest 25 mm above.
TEST_F(AssemblyTest, DecompositionStacksBowlsOverHalfABowlApart) {
  for (double r : RisesAfterTwoSeconds(Scene("bowl_stack_decomposition.xml"))) EXPECT_GT(r, 0.0766 / 2);
}

}  // namespace
}  // namespace kcbp::sim
