// Contact sets at rest (kcbp::ContactMemory, kept in mjData's plugin_state): a resting object keeps
// its contacts from step to step, and the memory behaves as MuJoCo state (saved and restored with
// mj_getState / mj_setState, cleared by mj_resetData, untouched by mj_forward).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "contact_sets.h"
#include "fixture.h"

namespace kcbp::sim {
namespace {

using ContactSetTest = MujocoTest;

struct Rest {
  int changes = 0;      // steps whose contact set differs from the step before
  double fastest = 0;   // largest |qvel| entry
};

// Steps 5 s (the ball settles), then counts over the next second.
Rest MeasureRest(const mjModel* m, mjData* d) {
  while (d->time < 5.0) mj_step(m, d);
  Rest r;
  ContactPoints before = ObjectContacts(m, d);
  while (d->time < 6.0) {
    mj_step(m, d);
    ContactPoints now = ObjectContacts(m, d);
    r.changes += ContactSetChanged(before, now);
    before.swap(now);
    for (int i = 0; i < m->nv; ++i) r.fastest = std::max(r.fastest, std::fabs(d->qvel[i]));
  }
  return r;
}

// The mesh ball on the torus ring: its 4 contacts come from a ring of nearly equally deep
// candidates. Without memory the deepest of them changes with every micrometre of rocking and the
// set alternated at most steps (measured: 285 of 500 steps, |qvel| up to 0.02); with it the set
// holds and the ball comes to rest.
TEST_F(ContactSetTest, BallOnTorusRingKeepsItsContactSet) {
  auto [m, d] = Load("ball_torus.xml");
  ASSERT_TRUE(m);
  const Rest with = MeasureRest(m.get(), d.get());
  EXPECT_LE(with.changes, 5) << "of 500 steps";
  EXPECT_LT(with.fastest, 2e-3);

  std::string error;
  ModelPtr off = LoadSceneWithConfig("ball_torus.xml", "memory", "false", &error);
  ASSERT_TRUE(off) << error;
  DataPtr d_off(mj_makeData(off.get()));
  const Rest without = MeasureRest(off.get(), d_off.get());
  EXPECT_GT(without.changes, 100) << "the case the memory is for should show without it";
  EXPECT_GT(without.fastest, 4 * with.fastest);
}

// Persistence (config `persist`, on by default): at rest most steps carry the pair's contacts to
// the new pose instead of querying, and the ball rests where it rests when every step queries,
// as still. A carried step shows in the pair's slot (contact_sets.h: CountCarried).
struct Carried {
  int steps = 0;       // steps that carried the contacts
  double z = 0;        // the body's height at the end
  double fastest = 0;  // largest |qvel| entry
};

// Steps to 5 s, then counts over the next second; one pair is in contact at a time (the others,
// such as the object against the floor, hold nothing).
Carried MeasureCarried(const mjModel* m, mjData* d) {
  while (d->time < 5.0) mj_step(m, d);
  Carried c;
  const int n = m->plugin_statenum[0];
  std::vector<mjtNum> before(d->plugin_state, d->plugin_state + n);
  while (d->time < 6.0) {
    mj_step(m, d);
    const CarriedPairs pairs = CountCarried(m, before, d);
    EXPECT_EQ(pairs.in_contact, 1) << "one pair in contact";
    c.steps += pairs.carried;
    before.assign(d->plugin_state, d->plugin_state + n);
    for (int i = 0; i < m->nv; ++i) c.fastest = std::max(c.fastest, std::fabs(d->qvel[i]));
  }
  c.z = d->qpos[2];
  return c;
}

// With persist on (`on`) most resting steps carry the pair's contacts and with persist 0 (`off`)
// none do; the body rests as high either way (within 20 um), at `z` (within 1 mm), and still.
void ExpectCarriedAndRestingAsQueried(const mjModel* on, const mjModel* off, double z, const char* where) {
  DataPtr d_on(mj_makeData(on)), d_off(mj_makeData(off));
  const Carried carried = MeasureCarried(on, d_on.get()), queried = MeasureCarried(off, d_off.get());
  EXPECT_GT(carried.steps, 400) << "of 500 steps at rest (measured: 497 for the ball)";
  EXPECT_EQ(queried.steps, 0);
  EXPECT_NEAR(carried.z, queried.z, 20e-6);
  EXPECT_NEAR(carried.z, z, 1e-3) << where;
  EXPECT_LT(carried.fastest, 2e-3);
}

TEST_F(ContactSetTest, RestingBallCarriesItsContactsAndRestsAsWhenQueried) {
  ModelPtr m = Scene("ball_torus.xml");
  ASSERT_TRUE(m);
  ASSERT_EQ(m->plugin_statenum[0] % kSlotSize, 0) << "whole slots, one a pair";
  std::string error;
  ModelPtr off = LoadSceneWithConfig("ball_torus.xml", "persist", "0", &error);
  ASSERT_TRUE(off) << error;
  ExpectCarriedAndRestingAsQueried(m.get(), off.get(), 0.1063, "the geometric rest height (ball_torus.xml)");
}

// The same with the slot's frames swapped: a box lid declared before the ring it lies on, so the
// lower geom of the pair is the primitive and the core's first shape (the mesh) is the higher
// one. Carried contacts whose normals or poses were mapped wrongly between the two frames would
// throw the lid off the ring or sink it.
TEST_F(ContactSetTest, LidDeclaredBeforeItsRingRestsTheSameCarried) {
  auto xml = [](const char* persist) {
    return std::string(R"(<mujoco><option timestep="0.002"/>
      <extension><plugin plugin="kcbp.collision"><instance name="kcbp"><config key="persist" value=")") + persist +
           R"("/></instance></plugin></extension>
      <asset><mesh name="torus" builtin="supertorus" params="48 0.4 1 1" scale="0.1 0.1 0.1"/></asset>
      <worldbody>
        <body name="lid" pos="0.003 0.002 0.1"><freejoint/>
          <geom name="lid" type="box" size="0.15 0.15 0.01" mass="0.2"/></body>
        <body name="ring"><geom name="ring" type="mesh" mesh="torus"><plugin instance="kcbp"/></geom></body>
      </worldbody></mujoco>)";
  };
  std::string error;
  ModelPtr on = LoadXmlString(xml("3e-5"), &error), off = LoadXmlString(xml("0"), &error);
  ASSERT_TRUE(on && off) << error;
  ASSERT_LT(mj_name2id(on.get(), mjOBJ_GEOM, "lid"), mj_name2id(on.get(), mjOBJ_GEOM, "ring"));
  ASSERT_EQ(on->plugin_statenum[0] % kSlotSize, 0) << "whole slots, one a pair";
  ExpectCarriedAndRestingAsQueried(on.get(), off.get(), 0.05, "on the ring's top (0.04) by the lid's half thickness, not through it");
}

// A bowl standing on the floor on its foot ring: MuJoCo's plane-mesh collision re-chooses four of
// the ring's equally deep hull vertices every step, and the bowl rocks on its own; kcbp's plane
// contacts (config plane, kcbp by default) are kept by the memory, and it stands still.
TEST_F(ContactSetTest, BowlOnTheFloorStandsStillWithKcbpPlaneContacts) {
  auto xml = [](const char* plane) {
    return std::string(R"(<mujoco><compiler meshdir=")") + ModelsDir() + R"(/meshes"/><option timestep="0.002"/>
      <extension><plugin plugin="kcbp.collision"><instance name="kcbp"><config key="plane" value=")" + plane +
           R"("/></instance></plugin></extension>
      <asset><mesh name="bowl" file="bowl.stl"/></asset>
      <worldbody><geom name="floor" type="plane" size="0.5 0.5 0.01"/>
        <body name="bowl" pos="0 0 0.0383"><freejoint/>
          <geom name="bowl" type="mesh" mesh="bowl" mass="0.2"><plugin instance="kcbp"/></geom></body>
      </worldbody></mujoco>)";
  };
  auto fastest_after_2s = [](const mjModel* m, mjData* d, int* changes) {
    while (d->time < 2.0) mj_step(m, d);
    double fastest = 0;
    *changes = 0;
    ContactPoints before = AllContacts(m, d);
    while (d->time < 3.0) {
      mj_step(m, d);
      ContactPoints now = AllContacts(m, d);
      *changes += ContactSetChanged(before, now);
      before.swap(now);
      for (int i = 0; i < m->nv; ++i) fastest = std::max(fastest, std::fabs(d->qvel[i]));
    }
    return fastest;
  };
  std::string error;
  ModelPtr ours = LoadXmlString(xml("kcbp"), &error), theirs = LoadXmlString(xml("mujoco"), &error);
  ASSERT_TRUE(ours && theirs) << error;
  DataPtr d_ours(mj_makeData(ours.get())), d_theirs(mj_makeData(theirs.get()));
  int changes_ours = 0, changes_theirs = 0;
  const double still = fastest_after_2s(ours.get(), d_ours.get(), &changes_ours);
  const double rocking = fastest_after_2s(theirs.get(), d_theirs.get(), &changes_theirs);
  EXPECT_EQ(d_ours->ncon, 4);
  EXPECT_EQ(changes_ours, 0) << "of 500 steps";
  EXPECT_LT(still, 1e-6);
  EXPECT_GT(changes_theirs, 50) << "MuJoCo's own plane contacts, the case this is for";
  EXPECT_GT(rocking, 1e-3);
  EXPECT_NEAR(d_ours->qpos[2], d_theirs->qpos[2], 1e-3) << "both stand on the foot ring";
}

// Saves a's integration state, leaves an mj_forward behind in b (its buffer must not land), restores
// the state into b, and checks that both continue bit for bit.
void ExpectSavedStateContinues(const mjModel* m, mjData* a, mjData* b) {
  const int size = mj_stateSize(m, mjSTATE_INTEGRATION);
  std::vector<mjtNum> saved(size), sa(size), sb(size);
  mj_getState(m, a, saved.data(), mjSTATE_INTEGRATION);
  bool remembered = false;
  for (int i = 0; i < m->plugin_statenum[0]; ++i) remembered = remembered || a->plugin_state[i] != 0;
  ASSERT_TRUE(remembered) << "the ball is on the ring: its pair remembers contacts";
  mj_forward(m, b);
  mj_setState(m, b, saved.data(), mjSTATE_INTEGRATION);
  for (int step = 0; step < 300; ++step) {
    mj_step(m, a), mj_step(m, b);
    mj_getState(m, a, sa.data(), mjSTATE_INTEGRATION);
    mj_getState(m, b, sb.data(), mjSTATE_INTEGRATION);
    ASSERT_TRUE(BitIdentical(sa, sb)) << "at step " << step;
  }
}

// The integration state (mjSTATE_INTEGRATION: full physics, plugin state included, and the
// solver's warmstart) saved mid-contact and restored into another mjData, one with a different
// history, continues bit for bit as the original did.
TEST_F(ContactSetTest, SavedStateContinuesIdenticallyElsewhere) {
  ModelPtr m = Scene("ball_torus.xml");
  ASSERT_TRUE(m);
  ASSERT_GT(m->nplugin, 0);
  ASSERT_GT(m->plugin_statenum[0], 0) << "the pair's memory lives in plugin_state";
  DataPtr a(mj_makeData(m.get())), b(mj_makeData(m.get()));
  while (a->time < 1.5) mj_step(m.get(), a.get());
  while (b->time < 0.9) mj_step(m.get(), b.get());  // in contact too, elsewhere in its history
  ExpectSavedStateContinues(m.get(), a.get(), b.get());  // settling: every step queried
  while (a->time < 5.5) mj_step(m.get(), a.get());
  ExpectSavedStateContinues(m.get(), a.get(), b.get());  // at rest: most steps carried (persistence)
}

// Tracking (config `track`, on by default): the settling bowl stack measures its remembered
// vertices again at most steps instead of generating contacts (its trajectory differs from
// track 0's), and the generation tracking follows lives in plugin_state too: a state saved while
// the bowls settle continues bit for bit elsewhere.
TEST_F(ContactSetTest, TrackedStateContinuesIdenticallyElsewhere) {
  ModelPtr m = Scene("bowl_stack.xml");
  std::string error;
  ModelPtr off = LoadSceneWithConfig("bowl_stack.xml", "track", "0", &error);
  ASSERT_TRUE(m);
  ASSERT_TRUE(off) << error;
  DataPtr a(mj_makeData(m.get())), b(mj_makeData(m.get())), c(mj_makeData(off.get()));
  while (a->time < 0.8) mj_step(m.get(), a.get());
  while (c->time < 0.8) mj_step(off.get(), c.get());
  bool differs = false;
  for (int i = 0; i < m->nq; ++i) differs = differs || a->qpos[i] != c->qpos[i];
  EXPECT_TRUE(differs) << "tracking acts: the contacts differ from generated ones within the motion";
  while (b->time < 0.5) mj_step(m.get(), b.get());
  ExpectSavedStateContinues(m.get(), a.get(), b.get());
}

// plugin_state is the user's to set (mj_setState): whatever it holds, a step neither crashes nor
// writes a non-finite contact, and the bodies stay finite. Mid-contact on the settling bowl stack
// (tracking, persistence and the memory all read it), the ball resting on the ring, the sphere in
// the bowl (a mesh against a primitive) and the mug on its peg: the
// state filled with NaN, with huge values, with small integers (indices in and out of range),
// and the real state with every one of its entries replaced in turn by such values. Before
// persistence checked what it carries, 10 of these entries (a remembered contact's distance,
// points or normal) made MuJoCo's accelerations blow up.
TEST_F(ContactSetTest, AnyPluginStateGivesFiniteContacts) {
  for (const char* scene : {"bowl_stack.xml", "ball_torus.xml", "ball_bowl.xml", "mug_peg.xml"}) {
    ModelPtr m = Scene(scene);
    ASSERT_TRUE(m) << scene;
    ASSERT_GT(m->plugin_statenum[0], 0) << scene;
    DataPtr d(mj_makeData(m.get()));
    while (d->time < 0.8) mj_step(m.get(), d.get());
    const int n = m->plugin_statenum[0];
    const std::vector<mjtNum> real(d->plugin_state, d->plugin_state + n);
    DataPtr e(mj_makeData(m.get()));
    uint64_t seed = 12345;
    auto next = [&] {  // splitmix64: the same values on every run
      uint64_t z = (seed += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull, z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return z ^ (z >> 31);
    };
    auto odd = [&](int kind) -> mjtNum {
      switch (kind % 5) {
        case 0: return std::nan("");
        case 1: return 1e300 * ((next() & 1) ? 1 : -1);
        case 2: return static_cast<mjtNum>(static_cast<int64_t>(next() % 20000) - 10);  // an index
        case 3: return static_cast<mjtNum>(next() % 3);                                 // a flag or a count
        default: return INFINITY;
      }
    };
    auto check = [&](const std::vector<mjtNum>& state, const std::string& what) {
      mj_copyData(e.get(), m.get(), d.get());
      std::copy(state.begin(), state.end(), e->plugin_state);
      for (int step = 0; step < 3; ++step) {
        mj_step(m.get(), e.get());
        for (int c = 0; c < e->ncon; ++c) {
          const mjContact& con = e->contact[c];
          bool finite = std::isfinite(con.dist);
          for (int i = 0; i < 3; ++i) finite = finite && std::isfinite(con.pos[i]) && std::isfinite(con.frame[i]);
          ASSERT_TRUE(finite) << scene << ", " << what << ", step " << step << ", contact " << c;
        }
        for (int i = 0; i < m->nq; ++i) ASSERT_TRUE(std::isfinite(e->qpos[i])) << scene << ", " << what;
        ASSERT_EQ(e->warning[mjWARN_BADQACC].number, 0) << scene << ", " << what << ", step " << step;
      }
    };
    for (int kind = 0; kind < 5; ++kind) check(std::vector<mjtNum>(n, odd(kind)), "filled, kind " + std::to_string(kind));
    for (int i = 0; i < n; ++i) {
      std::vector<mjtNum> state = real;
      state[i] = odd(static_cast<int>(next() % 5));
      check(state, "entry " + std::to_string(i));
    }
  }
}

// mj_forward reads the memory and leaves it as it was; mj_resetData clears it.
TEST_F(ContactSetTest, ForwardLeavesTheMemoryAndResetClearsIt) {
  auto [m, d] = Load("ball_torus.xml");
  ASSERT_TRUE(m);
  while (d->time < 1.5) mj_step(m.get(), d.get());
  const int n = m->plugin_statenum[0];
  std::vector<mjtNum> before(d->plugin_state, d->plugin_state + n);
  mj_forward(m.get(), d.get());
  mj_forward(m.get(), d.get());
  EXPECT_TRUE(BitIdentical(before, std::vector<mjtNum>(d->plugin_state, d->plugin_state + n)));
  mj_resetData(m.get(), d.get());
  for (int i = 0; i < n; ++i) ASSERT_EQ(d->plugin_state[i], 0.0) << i;
}

}  // namespace
}  // namespace kcbp::sim
