// Contact sets at rest (kcbp::ContactMemory, kept in mjData's plugin_state): a resting object keeps
// its contacts from step to step, and the memory behaves as MuJoCo state (saved and restored with
// mj_getState / mj_setState, cleared by mj_resetData, untouched by mj_forward).
#include <cmath>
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
  ModelPtr m = Scene("ball_torus.xml");
  ASSERT_TRUE(m);
  DataPtr d(mj_makeData(m.get()));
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
  const int size = mj_stateSize(m.get(), mjSTATE_INTEGRATION);
  std::vector<mjtNum> saved(size);
  mj_getState(m.get(), a.get(), saved.data(), mjSTATE_INTEGRATION);
  bool remembered = false;
  for (int i = 0; i < m->plugin_statenum[0]; ++i) remembered = remembered || a->plugin_state[i] != 0;
  ASSERT_TRUE(remembered) << "the ball rests on the ring: its pair remembers contacts";
  mj_forward(m.get(), b.get());  // an mj_forward left behind: its buffer must not land
  mj_setState(m.get(), b.get(), saved.data(), mjSTATE_INTEGRATION);
  std::vector<mjtNum> sa(size), sb(size);
  for (int step = 0; step < 300; ++step) {
    mj_step(m.get(), a.get()), mj_step(m.get(), b.get());
    mj_getState(m.get(), a.get(), sa.data(), mjSTATE_INTEGRATION);
    mj_getState(m.get(), b.get(), sb.data(), mjSTATE_INTEGRATION);
    ASSERT_TRUE(BitIdentical(sa, sb)) << "at step " << step;
  }
}

// mj_forward reads the memory and leaves it as it was; mj_resetData clears it.
TEST_F(ContactSetTest, ForwardLeavesTheMemoryAndResetClearsIt) {
  ModelPtr m = Scene("ball_torus.xml");
  ASSERT_TRUE(m);
  DataPtr d(mj_makeData(m.get()));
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
