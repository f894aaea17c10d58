// Small inline MJCF models for the plugin-behaviour tests (builtin meshes, no files).
#pragma once
#include <string>

namespace kcbp::sim {

// A torus (kcbp) with a ball mesh (kcbp) falling into it, plus a box and a plain mesh pair
// that kcbp does not own. `config` is inserted into the kcbp instance (e.g. <config .../>).
inline std::string TorusBallXml(const std::string& config = "", const std::string& extra_body = "") {
  return R"(<mujoco>
  <option timestep="0.002"/>
  <extension><plugin plugin="kcbp.collision"><instance name="kcbp">)" + config + R"(</instance></plugin></extension>
  <asset>
    <mesh name="torus" builtin="supertorus" params="32 0.4 1 1" scale="0.1 0.1 0.1"/>
    <mesh name="ball" builtin="sphere" params="2" scale="0.08 0.08 0.08"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <geom name="torus" type="mesh" mesh="torus" pos="0 0 0.04"><plugin instance="kcbp"/></geom>
    <body name="ball" pos="0.01 0 0.25"><freejoint/>
      <geom name="ball" type="mesh" mesh="ball" mass="0.2"><plugin instance="kcbp"/></geom>
    </body>
    <body name="plain" pos="0.5 0 0.2"><freejoint/>
      <geom name="plain" type="mesh" mesh="ball" mass="0.2" contype="2" conaffinity="2"/>
    </body>
    <geom name="plain_floor" type="mesh" mesh="torus" pos="0.5 0 0.04" contype="2" conaffinity="2"/>
    )" + extra_body + R"(
  </worldbody>
</mujoco>)";
}

}  // namespace kcbp::sim
