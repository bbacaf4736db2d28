<!-- quadsim quadrotor, thesis Table 5-1, plus configuration (docs/physics.md).
     Rotor 1 at (+l,0,0) (front, red marker), 2 at (0,-l,0), 3 at (-l,0,0), 4 at (0,+l,0), l = 0.5 m.
     Parameters: see models/README.md (units, sources). Every quadsim_* numeric below is optional;
     when absent quadsim uses the Table 5-1 default. The rotor gear's yaw entry only gives the spin
     direction (its sign): quadsim rewrites its magnitude to quadsim_k_d / quadsim_k_t on load. -->
<mujoco model="quadrotor">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <!-- userdata[0] holds the per-run context pointer (plugin/quad_model.h RunContext). -->
  <size nuserdata="8"/>
  <include file="scene.xml"/>

  <custom>
    <numeric name="quadsim_mode" data="0"/>                  <!-- 0 ideal, 1 bldc (docs/actuation.md) -->
    <numeric name="quadsim_k_t" data="2.9842e-5"/>           <!-- N/(rad/s)^2, Table 5-1 -->
    <numeric name="quadsim_k_d" data="3.232e-7"/>            <!-- N m/(rad/s)^2, Table 5-1 -->
    <numeric name="quadsim_j_r" data="2.8385e-5"/>           <!-- kg m^2, Table 5-1 -->
    <numeric name="quadsim_omega_max" data="1256.6370614359"/> <!-- rad/s = 400 pi, Table 5-1 -->
    <numeric name="quadsim_arm_length" data="0.5"/>          <!-- m, Table 5-1 -->
    <numeric name="quadsim_motor_a0" data="189.63"/>         <!-- rad/s^2, (3.42) -->
    <numeric name="quadsim_motor_a1" data="6.0612"/>         <!-- 1/s, (3.42) -->
    <numeric name="quadsim_motor_a2" data="0.0122"/>         <!-- 1/rad, (3.42) -->
    <numeric name="quadsim_motor_d" data="280.19"/>          <!-- rad/(s^2 V), (3.42) -->
    <numeric name="quadsim_v_max" data="0"/>                 <!-- V; 0 = steady voltage at omega_max -->
    <!-- Aerodynamics, used only by scenarios with an `air` map (models/README.md: sources) -->
    <numeric name="quadsim_drag_body" data="0.03 0.03 0.05"/> <!-- N/(m/s)^2, C = diag(cx cy cz), body frame -->
    <numeric name="quadsim_drag_rotor" data="7e-5"/>         <!-- N/((rad/s)(m/s)), H-force -->
    <numeric name="quadsim_rotor_radius" data="0.12"/>       <!-- m, ground effect -->
  </custom>

  <asset>
    <material name="quadsim_frame" rgba="0.15 0.15 0.17 1" specular="0.4" shininess="0.5"/>
    <material name="quadsim_arm" rgba="0.30 0.30 0.33 1" specular="0.3"/>
    <!-- rotors 1 and 3 (yaw reaction +K_D Omega^2, spinning clockwise seen from above): orange;
         rotors 2 and 4 (counter-clockwise): cyan -->
    <material name="quadsim_rotor_cw" rgba="1.0 0.55 0.1 0.55"/>
    <material name="quadsim_rotor_ccw" rgba="0.1 0.75 1.0 0.55"/>
    <material name="quadsim_front" rgba="0.9 0.1 0.1 1" emission="0.5"/>
    <material name="quadsim_payload" rgba="0.75 0.6 0.3 1"/>
  </asset>

  <worldbody>
    <body name="quadrotor" pos="0 0 0">
      <freejoint name="quadrotor_root"/>
      <!-- Table 5-1: m = 1.5 kg, Ixx = Iyy = 3.8278e-3, Izz = 7.1345e-4 kg m^2 (about the COM,
           principal axes = body axes). Geoms below are visual only (mass 0, no contact). -->
      <inertial pos="0 0 0" mass="1.5" diaginertia="3.8278e-3 3.8278e-3 7.1345e-4"/>
      <camera name="chase" mode="trackcom" pos="-3.0 -3.0 1.8" xyaxes="0.707 -0.707 0 0.25 0.25 0.935" fovy="50"/>
      <geom name="hub" type="box" size="0.08 0.08 0.025" material="quadsim_frame"
            contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="front_marker" type="sphere" pos="0.11 0 0.01" size="0.025" material="quadsim_front"
            contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm1" type="capsule" fromto="0 0 0 0.5 0 0" size="0.012"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm2" type="capsule" fromto="0 0 0 0 -0.5 0" size="0.012"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm3" type="capsule" fromto="0 0 0 -0.5 0 0" size="0.012"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm4" type="capsule" fromto="0 0 0 0 0.5 0" size="0.012"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor1_disc" type="cylinder" pos="0.5 0 0.025" size="0.12 0.004"
            material="quadsim_rotor_cw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor1_hub" type="cylinder" pos="0.5 0 0.01" size="0.02 0.015"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor2_disc" type="cylinder" pos="0 -0.5 0.025" size="0.12 0.004"
            material="quadsim_rotor_ccw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor2_hub" type="cylinder" pos="0 -0.5 0.01" size="0.02 0.015"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor3_disc" type="cylinder" pos="-0.5 0 0.025" size="0.12 0.004"
            material="quadsim_rotor_cw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor3_hub" type="cylinder" pos="-0.5 0 0.01" size="0.02 0.015"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor4_disc" type="cylinder" pos="0 0.5 0.025" size="0.12 0.004"
            material="quadsim_rotor_ccw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor4_hub" type="cylinder" pos="0 0.5 0.01" size="0.02 0.015"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <site name="rotor1" pos="0.5 0 0" size="0.01" rgba="1 1 1 0" group="4"/>
      <site name="rotor2" pos="0 -0.5 0" size="0.01" rgba="1 1 1 0" group="4"/>
      <site name="rotor3" pos="-0.5 0 0" size="0.01" rgba="1 1 1 0" group="4"/>
      <site name="rotor4" pos="0 0.5 0" size="0.01" rgba="1 1 1 0" group="4"/>
    </body>
  </worldbody>

  <!-- One actuator per rotor, site transmission: force K_T Omega^2 along the site's z axis and
       yaw reaction torque (+/-)(K_D/K_T) times that force about it. All three types "user": the
       quadsim callbacks compute them (na = 4 in both modes; act = rotor speed in bldc mode). -->
  <actuator>
    <general name="rotor1" site="rotor1" gear="0 0 1 0 0 0.0108303733"
             dyntype="user" gaintype="user" biastype="user"/>
    <general name="rotor2" site="rotor2" gear="0 0 1 0 0 -0.0108303733"
             dyntype="user" gaintype="user" biastype="user"/>
    <general name="rotor3" site="rotor3" gear="0 0 1 0 0 0.0108303733"
             dyntype="user" gaintype="user" biastype="user"/>
    <general name="rotor4" site="rotor4" gear="0 0 1 0 0 -0.0108303733"
             dyntype="user" gaintype="user" biastype="user"/>
  </actuator>
</mujoco>
