<!-- mug_hook.xml with the mug as object_sim's 14-piece convex decomposition (plain MuJoCo). The
     pieces leave the handle's hole open, so this mug hangs on the arm too (about 2 mm higher
     than the real mesh: the pieces bulge into the hole). -->
<mujoco model="mug_hook_decomposition">
  <compiler meshdir="../meshes/object_sim/mug"/>
  <option timestep="0.002"/>
  <asset>
    <mesh file="contact0.stl"/> <mesh file="contact1.stl"/> <mesh file="contact2.stl"/>
    <mesh file="contact3.stl"/> <mesh file="contact4.stl"/> <mesh file="contact5.stl"/>
    <mesh file="contact6.stl"/> <mesh file="contact7.stl"/> <mesh file="contact8.stl"/>
    <mesh file="contact9.stl"/> <mesh file="contact10.stl"/> <mesh file="contact11.stl"/>
    <mesh file="contact12.stl"/> <mesh file="contact13.stl"/>
  </asset>
  <default>
    <default class="mug">
      <geom type="mesh" mass="0.0214" rgba="0.2 0.3 0.8 1"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <body name="hook">
      <geom name="post" type="capsule" fromto="0 -0.07 0 0 -0.07 0.2" size="0.006" rgba="0.5 0.5 0.6 1"/>
      <geom name="arm" type="capsule" fromto="0 -0.07 0.2 0 0.03 0.2" size="0.004" rgba="0.5 0.5 0.6 1"/>
      <geom name="tip" type="capsule" fromto="0 0.03 0.2 0 0.03 0.215" size="0.004" rgba="0.5 0.5 0.6 1"/>
    </body>
    <body name="mug" pos="0.0006 0 0.1593" quat="0.8183 0 -0.5748 0">
      <freejoint/>
      <geom class="mug" mesh="contact0"/> <geom class="mug" mesh="contact1"/> <geom class="mug" mesh="contact2"/>
      <geom class="mug" mesh="contact3"/> <geom class="mug" mesh="contact4"/> <geom class="mug" mesh="contact5"/>
      <geom class="mug" mesh="contact6"/> <geom class="mug" mesh="contact7"/> <geom class="mug" mesh="contact8"/>
      <geom class="mug" mesh="contact9"/> <geom class="mug" mesh="contact10"/> <geom class="mug" mesh="contact11"/>
      <geom class="mug" mesh="contact12"/> <geom class="mug" mesh="contact13"/>
    </body>
  </worldbody>
</mujoco>
