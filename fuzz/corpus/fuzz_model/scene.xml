<!-- quadsim common scene: floor, lights, sky, world cameras. Included by every quadrotor model
     (models/quadrotor*.xml); loads standalone as an empty world. Units: m, rad. -->
<mujoco model="quadsim_scene">
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <quality shadowsize="4096"/>
    <map znear="0.01" zfar="200"/>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <asset>
    <texture name="quadsim_sky" type="skybox" builtin="gradient" rgb1="0.45 0.62 0.85"
             rgb2="0.05 0.08 0.15" width="128" height="128"/>
    <texture name="quadsim_grid" type="2d" builtin="checker" rgb1="0.25 0.28 0.30"
             rgb2="0.35 0.38 0.40" width="512" height="512" mark="edge" markrgb="0.6 0.6 0.6"/>
    <material name="quadsim_floor" texture="quadsim_grid" texrepeat="40 40" texuniform="false"
              reflectance="0.1"/>
  </asset>
  <worldbody>
    <light name="sun" pos="0 0 20" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"
           castshadow="true"/>
    <light name="fill" pos="5 -5 8" dir="-0.5 0.5 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <!-- 40 m x 40 m floor at z = 0 (visual and contact; the quadrotor geoms do not collide). -->
    <geom name="floor" type="plane" size="20 20 0.1" material="quadsim_floor"/>
    <!-- Origin axes marker: x red, y green, z blue, 0.3 m. -->
    <geom name="origin_x" type="capsule" fromto="0 0 0.002 0.3 0 0.002" size="0.005"
          rgba="0.9 0.1 0.1 1" contype="0" conaffinity="0"/>
    <geom name="origin_y" type="capsule" fromto="0 0 0.002 0 0.3 0.002" size="0.005"
          rgba="0.1 0.9 0.1 1" contype="0" conaffinity="0"/>
    <geom name="origin_z" type="capsule" fromto="0 0 0 0 0 0.3" size="0.005"
          rgba="0.1 0.1 0.9 1" contype="0" conaffinity="0"/>
    <!-- Fixed perspective camera looking at the thesis set point region (0..4 m). -->
    <camera name="fixed" pos="7 -7 5" xyaxes="0.707 0.707 0 -0.33 0.33 0.88" fovy="45"/>
    <!-- Top-down camera over the origin. -->
    <camera name="top" pos="0 0 14" xyaxes="1 0 0 0 1 0" fovy="45"/>
  </worldbody>
</mujoco>
