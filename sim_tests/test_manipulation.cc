// Manipulation scenes: the Robotiq 2F-85 lifting the mug (gripper_mug.xml) and the mug hung by
// its handle on a hook (mug_hook.xml).
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fixture.h"
#include "reference.h"

namespace kcbp::sim {
namespace {

using ManipulationTest = MujocoTest;

int ActuatorId(const mjModel* m, const char* name) { return mj_name2id(m, mjOBJ_ACTUATOR, name); }

bool Touching(const mjModel* m, const mjData* d, int g1, int g2) {
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if ((c.geom[0] == g1 && c.geom[1] == g2) || (c.geom[0] == g2 && c.geom[1] == g1)) return true;
  }
  return false;
}

// ---- gripper_mug.xml ----------------------------------------------------------------------
// The script: descend 7.5 cm in 0.5 s (pads around the mug's body, their bottoms 4 cm above the
// floor), close the fingers over 0.3 s and settle until 1.4 s, then lift at 5 cm/s for 2 s.
constexpr double kDescend = 0.075, kCloseStart = 0.6, kLiftStart = 1.4, kLiftTime = 2.0, kLiftSpeed = 0.05;

void GripperScript(double t, double* lift, double* fingers) {
  if (t < kCloseStart) {
    *lift = -kDescend * std::min(1.0, t / 0.5);
    *fingers = 0;
  } else if (t < kLiftStart) {
    *lift = -kDescend;
    *fingers = 255 * std::min(1.0, (t - kCloseStart) / 0.3);
  } else {
    *lift = -kDescend + kLiftSpeed * std::min(t - kLiftStart, kLiftTime);
    *fingers = 255;
  }
}

// The mug's position and orientation in the gripper base's frame.
void MugInGripper(const mjModel* m, const mjData* d, double pos[3], double quat[4]) {
  int base = BodyId(m, "base"), mug = BodyId(m, "mug");
  double diff[3], base_inv[4];
  mju_sub3(diff, d->xpos + 3 * mug, d->xpos + 3 * base);
  mju_mulMatTVec3(pos, d->xmat + 9 * base, diff);
  mju_negQuat(base_inv, d->xquat + 4 * base);
  mju_mulQuat(quat, base_inv, d->xquat + 4 * mug);
}

double QuatAngle(const double a[4], const double b[4]) {
  double dot = std::fabs(mju_dot(a, b, 4));
  return 2 * std::acos(std::min(1.0, dot));
}

TEST_F(ManipulationTest, GripperLiftsMugAndHoldsItForTwoSeconds) {
  // Not Load's structured bindings: the lambdas below capture m and d (C++17 captures no bindings).
  ModelPtr m = Scene("gripper_mug.xml");
  ASSERT_TRUE(m);
  DataPtr d(mj_makeData(m.get()));
  const int lift = ActuatorId(m.get(), "lift"), fingers = ActuatorId(m.get(), "fingers_actuator");
  const int mug = GeomId(m.get(), "mug"), left = GeomId(m.get(), "left_pad"), right = GeomId(m.get(), "right_pad");
  ASSERT_GE(lift, 0);
  ASSERT_GE(fingers, 0);
  mj_forward(m.get(), d.get());
  const double mug_z0 = BodyPos(m.get(), d.get(), "mug")[2];
  const double gripper_z0 = BodyPos(m.get(), d.get(), "base")[2];

  auto step = [&] {
    GripperScript(d->time, d->ctrl + lift, d->ctrl + fingers);
    mj_step(m.get(), d.get());
  };
  while (d->time < kLiftStart) step();
  // Grasped: both pads on the mug, the mug still standing where it was.
  EXPECT_TRUE(Touching(m.get(), d.get(), mug, left));
  EXPECT_TRUE(Touching(m.get(), d.get(), mug, right));
  EXPECT_NEAR(BodyPos(m.get(), d.get(), "mug")[2], mug_z0, 1e-3);

  double pos0[3], quat0[4];
  MugInGripper(m.get(), d.get(), pos0, quat0);
  const double mug_lift_z0 = BodyPos(m.get(), d.get(), "mug")[2];
  const double gripper_lift_z0 = BodyPos(m.get(), d.get(), "base")[2];
  double slip = 0, turn = 0;
  bool held = true;
  while (d->time < kLiftStart + kLiftTime) {
    step();
    double pos[3], quat[4];
    MugInGripper(m.get(), d.get(), pos, quat);
    double dpos[3];
    mju_sub3(dpos, pos, pos0);
    slip = std::max(slip, mju_norm3(dpos));
    turn = std::max(turn, QuatAngle(quat, quat0));
    held = held && Touching(m.get(), d.get(), mug, left) && Touching(m.get(), d.get(), mug, right);
  }
  const double mug_rise = BodyPos(m.get(), d.get(), "mug")[2] - mug_lift_z0;
  const double gripper_rise = BodyPos(m.get(), d.get(), "base")[2] - gripper_lift_z0;
  RecordProperty("slip_mm", std::to_string(slip * 1e3));
  RecordProperty("turn_deg", std::to_string(turn * 180 / M_PI));
  RecordProperty("mug_rise_mm", std::to_string(mug_rise * 1e3));
  // The gripper went down and came up by the script (its position servo sags a few mm).
  EXPECT_NEAR(gripper_lift_z0, gripper_z0 - kDescend, 5e-3);
  EXPECT_NEAR(gripper_rise, kLiftSpeed * kLiftTime, 5e-3);
  // Held for the whole 2 s lift: in contact with both pads, within 3 mm and 2 degrees of where
  // it was in the gripper's frame, and risen with the gripper.
  EXPECT_TRUE(held);
  EXPECT_LT(slip, 3e-3);
  EXPECT_LT(turn, 2 * M_PI / 180);
  EXPECT_NEAR(mug_rise, gripper_rise, 3e-3);
  EXPECT_GT(BodyPos(m.get(), d.get(), "mug")[2], mug_z0 + 0.09);
}

// ---- mug_hook.xml -------------------------------------------------------------------------
// The hook's arm: a capsule along y. Its axis points, sampled every 0.5 mm within 2 cm of the
// mug's handle plane.
struct Arm {
  Vec3 a, axis;
  double half, r;
};

Arm HookArm(const mjModel* m, const mjData* d) {
  int g = GeomId(m, "arm");
  const mjtNum* x = d->geom_xmat + 9 * g;
  return {{d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1], d->geom_xpos[3 * g + 2]},
          {x[2], x[5], x[8]}, m->geom_size[3 * g + 1], m->geom_size[3 * g]};
}

// Where the arm's axis crosses the handle's plane (the mug file's y = 0 plane: the handle's loop
// lies in the file's x-z plane).
Vec3 ArmThroughHandlePlane(const mjModel* m, const mjData* d, const Arm& arm) {
  int mug = BodyId(m, "mug");
  const mjtNum* R = d->xmat + 9 * mug;
  Vec3 n = {R[1], R[4], R[7]}, o = {d->xpos[3 * mug], d->xpos[3 * mug + 1], d->xpos[3 * mug + 2]};
  double num = 0, den = 0;
  for (int i = 0; i < 3; ++i) {
    num += (o[i] - arm.a[i]) * n[i];
    den += arm.axis[i] * n[i];
  }
  double t = num / den;
  return {arm.a[0] + t * arm.axis[0], arm.a[1] + t * arm.axis[1], arm.a[2] + t * arm.axis[2]};
}

// The handle encircles the arm: rays in the handle's plane from the arm's axis, in 16
// directions, all hit the mug within 6 cm (with an open side, some would escape).
bool HandleAroundArm(const mjModel* m, const mjData* d, const std::vector<Triangle>& mug_tris, const Vec3& p) {
  int mug = BodyId(m, "mug");
  const mjtNum* R = d->xmat + 9 * mug;
  for (int k = 0; k < 16; ++k) {
    double a = 2 * M_PI * k / 16;
    Vec3 dir = {std::cos(a) * R[0] + std::sin(a) * R[2], std::cos(a) * R[3] + std::sin(a) * R[5],
                std::cos(a) * R[6] + std::sin(a) * R[8]};
    if (!(RayHit(mug_tris, p, dir) < 0.06)) return false;
  }
  return true;
}

// The geometric answer: the height offset s by which the mug, held at its orientation and
// horizontal position, would have to move down to just touch the arm (negative: it is s below
// touching, i.e. the soft contact's penetration). Bisection to 1 um on s in [-5, 5] mm.
double DropToTouch(const std::vector<Triangle>& mug_tris, const Arm& arm, const Vec3& centre) {
  std::vector<Triangle> near;
  for (const Triangle& t : mug_tris) {
    double dx = t[0][0] - centre[0], dy = t[0][1] - centre[1], dz = t[0][2] - centre[2];
    if (dx * dx + dy * dy + dz * dz < 0.04 * 0.04) near.push_back(t);
  }
  auto clearance = [&](double s) {  // min distance from the arm raised by s, minus its radius
    double best = std::numeric_limits<double>::infinity();
    for (double u = -0.02; u <= 0.02; u += 0.0005) {
      Vec3 p = {centre[0] + u * arm.axis[0], centre[1] + u * arm.axis[1], centre[2] + u * arm.axis[2] + s};
      best = std::min(best, Distance(near, p));
    }
    return best - arm.r;
  };
  double lo = -5e-3, hi = 5e-3;  // clearance(lo) > 0 > clearance(hi) when hanging
  if (!(clearance(lo) > 0 && clearance(hi) < 0)) return std::numeric_limits<double>::quiet_NaN();
  while (hi - lo > 1e-6) {
    double mid = 0.5 * (lo + hi);
    (clearance(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST_F(ManipulationTest, MugHangsOnHookByItsHandle) {
  // Not Load's structured bindings: the lambdas below capture m and d (C++17 captures no bindings).
  ModelPtr m = Scene("mug_hook.xml");
  ASSERT_TRUE(m);
  DataPtr d(mj_makeData(m.get()));
  const int mug = BodyId(m.get(), "mug");
  Run(m.get(), d.get(), 0.5);  // the 1.5 mm drop onto the arm
  double z_min = 1e9, z_max = -1e9;
  auto check = [&] {
    std::vector<Triangle> tris = WorldTriangles(m.get(), d.get(), GeomId(m.get(), "mug"));
    Arm arm = HookArm(m.get(), d.get());
    Vec3 p = ArmThroughHandlePlane(m.get(), d.get(), arm);
    EXPECT_TRUE(HandleAroundArm(m.get(), d.get(), tris, p)) << "t " << d->time;
    double s = DropToTouch(tris, arm, p);
    EXPECT_NEAR(s, 0.0, 1e-3) << "t " << d->time;
    RecordProperty("drop_to_touch_um_t" + std::to_string(static_cast<int>(std::lround(d->time))),
                   std::to_string(s * 1e6));
  };
  check();
  while (d->time < 3.0) {
    mj_step(m.get(), d.get());
    z_min = std::min(z_min, d->xpos[3 * mug + 2]);
    z_max = std::max(z_max, d->xpos[3 * mug + 2]);
  }
  check();
  // Hanging still for 2.5 s: the height within 1 mm, and below the arm (on it by the handle).
  EXPECT_LT(z_max - z_min, 1e-3);
  EXPECT_LT(z_max, HookArm(m.get(), d.get()).a[2] - 0.03);
  RecordProperty("mug_z", std::to_string(d->xpos[3 * mug + 2]));
}

TEST_F(ManipulationTest, HullDropsMugOffHook) {
  auto [m, d] = LoadAndRun("mug_hook.xml", Variant::kHull, 1.5);
  ASSERT_TRUE(m);
  // The hull has no hole: the arm starts inside it, pushes the mug off and it falls to the floor
  // (the hanging height is 0.157; the mug on the floor is under 0.07).
  EXPECT_LT(BodyPos(m.get(), d.get(), "mug")[2], 0.1);
}

}  // namespace
}  // namespace kcbp::sim
