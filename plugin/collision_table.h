// kcbp's entries in MuJoCo's process-global collision table (mjCOLLISIONFUNC).
//
// kcbp replaces mesh-mesh and mesh-{sphere, capsule, ellipsoid, cylinder, box}. A pair is kcbp's
// ("owned") when at least one of its geoms carries a kcbp.collision instance; every other pair
// goes to the function that was in the table before, so models without kcbp are unchanged bit
// for bit. Plane, hfield and sdf pairs are never touched.
#pragma once

namespace kcbp::plugin {

// kcbp.collision's registered plugin slot, used to recognise owned pairs; set at registration.
void SetPluginSlot(int slot);

// Counted: the first call saves the current entries and installs kcbp's, the last release puts
// the saved ones back. Called once per live model build (see model_build.cc).
void AcquireCollisionTable();
void ReleaseCollisionTable();

}  // namespace kcbp::plugin
