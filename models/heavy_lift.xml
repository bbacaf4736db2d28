<!-- quadsim heavy-lift quadrotor, 15 kg class (0.65 m arm, 28 inch propellers, X layout).
     Inertia from a component estimate, K_T and K_D from static propeller coefficients of a 28 inch
     propeller, motor constants a fit of (3.42) to a 100 rpm/V motor on a 12S (44.4 V) supply
     (models/README.md shows both).
     X layout as models/quadrotor_x.xml: rotor 1 front-right (c, -c), 2 rear-right (-c, -c), 3 rear-left
     (-c, c), 4 front-left (c, c), c = l/sqrt(2), l = 0.65 m; rotors 1 and 3 yaw reaction +K_D Omega^2.
     Parameters and their sources: models/README.md. Visual geoms are at the vehicle's own scale
     (mass 0, no contact); the renderer's chase camera frames the vehicle from their size. -->
<mujoco model="heavy_lift">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <!-- userdata[0] holds the per-run context pointer (plugin/quad_model.h RunContext). -->
  <size nuserdata="8"/>
  <include file="scene.xml"/>

  <custom>
    <numeric name="quadsim_mode" data="0"/>                      <!-- 0 ideal, 1 bldc (docs/actuation.md) -->
    <numeric name="quadsim_k_t" data="0.00079386"/>       <!-- N/(rad/s)^2 -->
    <numeric name="quadsim_k_d" data="4.4929e-05"/>       <!-- N m/(rad/s)^2 -->
    <numeric name="quadsim_j_r" data="0.0045"/>       <!-- kg m^2 -->
    <numeric name="quadsim_omega_max" data="320"/>   <!-- rad/s -->
    <numeric name="quadsim_arm_length" data="0.65"/>   <!-- m -->
    <numeric name="quadsim_motor_a0" data="0"/>       <!-- rad/s^2, (3.42) -->
    <numeric name="quadsim_motor_a1" data="7.0531"/>   <!-- 1/s -->
    <numeric name="quadsim_motor_a2" data="0.0099842"/>   <!-- 1/rad -->
    <numeric name="quadsim_motor_d" data="73.859"/>     <!-- rad/(s^2 V) -->
    <numeric name="quadsim_v_max" data="44.4"/>         <!-- V, supply -->
    <!-- Aerodynamics, used only by scenarios with an `air` map (models/README.md: sources) -->
    <numeric name="quadsim_drag_body" data="0.09 0.09 0.2"/> <!-- N/(m/s)^2, C = diag(cx cy cz), body frame -->
    <numeric name="quadsim_drag_rotor" data="1.8e-3"/>         <!-- N/((rad/s)(m/s)), H-force -->
    <numeric name="quadsim_rotor_radius" data="0.3556"/>       <!-- m, ground effect -->
  </custom>

  <asset>
    <material name="quadsim_frame" rgba="0.15 0.15 0.17 1" specular="0.4" shininess="0.5"/>
    <material name="quadsim_arm" rgba="0.30 0.30 0.33 1" specular="0.3"/>
    <!-- rotors 1 and 3 (yaw reaction +K_D Omega^2): orange; rotors 2 and 4: cyan -->
    <material name="quadsim_rotor_ccw" rgba="1.0 0.55 0.1 0.55"/>
    <material name="quadsim_rotor_cw" rgba="0.1 0.75 1.0 0.55"/>
    <material name="quadsim_front" rgba="0.9 0.1 0.1 1" emission="0.5"/>
  </asset>

  <worldbody>
    <body name="quadrotor" pos="0 0 0">
      <freejoint name="quadrotor_root"/>
      <inertial pos="0 0 0" mass="15" diaginertia="1.136 1.136 2.212"/>
      <camera name="chase" mode="trackcom" pos="-5 -5 3" xyaxes="0.707 -0.707 0 0.25 0.25 0.935" fovy="50"/>
      <geom name="hub" type="box" size="0.2 0.2 0.06" material="quadsim_frame"
            contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="front_marker" type="sphere" pos="0.24 0 0.03" size="0.04" material="quadsim_front"
            contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm1" type="capsule" fromto="0 0 0 0.4596194078 -0.4596194078 0" size="0.025"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm2" type="capsule" fromto="0 0 0 -0.4596194078 -0.4596194078 0" size="0.025"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm3" type="capsule" fromto="0 0 0 -0.4596194078 0.4596194078 0" size="0.025"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="arm4" type="capsule" fromto="0 0 0 0.4596194078 0.4596194078 0" size="0.025"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor1_disc" type="cylinder" pos="0.4596194078 -0.4596194078 0.065" size="0.3556 0.005"
            material="quadsim_rotor_ccw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor1_hub" type="cylinder" pos="0.4596194078 -0.4596194078 0.03" size="0.045 0.03"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor2_disc" type="cylinder" pos="-0.4596194078 -0.4596194078 0.065" size="0.3556 0.005"
            material="quadsim_rotor_cw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor2_hub" type="cylinder" pos="-0.4596194078 -0.4596194078 0.03" size="0.045 0.03"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor3_disc" type="cylinder" pos="-0.4596194078 0.4596194078 0.065" size="0.3556 0.005"
            material="quadsim_rotor_ccw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor3_hub" type="cylinder" pos="-0.4596194078 0.4596194078 0.03" size="0.045 0.03"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor4_disc" type="cylinder" pos="0.4596194078 0.4596194078 0.065" size="0.3556 0.005"
            material="quadsim_rotor_cw" contype="0" conaffinity="0" group="1" mass="0"/>
      <geom name="rotor4_hub" type="cylinder" pos="0.4596194078 0.4596194078 0.03" size="0.045 0.03"
            material="quadsim_arm" contype="0" conaffinity="0" group="1" mass="0"/>
      <site name="rotor1" pos="0.4596194078 -0.4596194078 0" size="0.02" rgba="1 1 1 0" group="4"/>
      <site name="rotor2" pos="-0.4596194078 -0.4596194078 0" size="0.02" rgba="1 1 1 0" group="4"/>
      <site name="rotor3" pos="-0.4596194078 0.4596194078 0" size="0.02" rgba="1 1 1 0" group="4"/>
      <site name="rotor4" pos="0.4596194078 0.4596194078 0" size="0.02" rgba="1 1 1 0" group="4"/>
    </body>
  </worldbody>

  <!-- One actuator per rotor (as models/quadrotor.xml): the gear's yaw entry gives the spin
       direction; quadsim rewrites its magnitude to K_D/K_T on load. -->
  <actuator>
    <general name="rotor1" site="rotor1" gear="0 0 1 0 0 0.05659562139"
             dyntype="user" gaintype="user" biastype="user"/>
    <general name="rotor2" site="rotor2" gear="0 0 1 0 0 -0.05659562139"
             dyntype="user" gaintype="user" biastype="user"/>
    <general name="rotor3" site="rotor3" gear="0 0 1 0 0 0.05659562139"
             dyntype="user" gaintype="user" biastype="user"/>
    <general name="rotor4" site="rotor4" gear="0 0 1 0 0 -0.05659562139"
             dyntype="user" gaintype="user" biastype="user"/>
  </actuator>
</mujoco>
