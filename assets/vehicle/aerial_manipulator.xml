<!-- The vehicle under test: a 2.3 kg X-configuration quadrotor (10-inch rotors) carrying a 3-joint
     pitch arm with a two-finger gripper, an IMU and a forward-looking RGB-D camera.
     Frames: body x forward, y left, z up. Include it into a scene with <include file="..."/>;
     the scene places it by moving the "vehicle" body's pos or the free joint's qpos. -->
<mujoco model="aerial_manipulator">
  <compiler angle="radian" inertiafromgeom="true" autolimits="true"/>

  <default>
    <default class="am">
      <geom contype="1" conaffinity="1" condim="3" friction="0.8 0.005 0.0001" rgba="0.25 0.27 0.3 1"/>
      <default class="am_visual">
        <geom contype="0" conaffinity="0" group="1" mass="0"/>
      </default>
      <default class="am_rotor">
        <!-- Thrust along the rotor site's z axis, first-order motor lag (tau = 30 ms),
             reaction yaw torque 0.016 m x thrust (sign set per rotor by its spin direction). -->
        <general dyntype="filter" dynprm="0.03" gaintype="fixed" gainprm="1" biastype="none"
                 ctrlrange="0 14"/>
      </default>
      <default class="am_link">
        <geom type="capsule" size="0.014" rgba="0.55 0.57 0.6 1"/>
      </default>
      <default class="am_servo">
        <joint type="hinge" axis="0 1 0" damping="3" armature="0.02"/>
      </default>
      <default class="am_finger">
        <joint type="slide" axis="0 1 0" range="0 0.048" damping="2" armature="0.002"/>
        <geom type="box" condim="4" friction="1.2 0.02 0.001" solref="0.01 1" solimp="0.95 0.99 0.001"
              rgba="0.15 0.15 0.15 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="vehicle" pos="0 0 1.5" childclass="am">
      <freejoint name="vehicle_root"/>
      <!-- Centre plate with flight electronics. -->
      <geom name="frame" type="box" size="0.1 0.08 0.025" mass="0.42"/>
      <!-- Battery, placed so the centre of mass of the whole vehicle in its home pose (keyframe
           "home") lies on the rotor axis of symmetry: the open-loop hover check depends on it. -->
      <geom name="battery" type="box" pos="-0.1685 0 -0.01" size="0.065 0.04 0.024" mass="0.75"
            rgba="0.15 0.2 0.5 1"/>
      <!-- Rotor arms and motors, X configuration, rotor centres 0.255 m from the centre. -->
      <geom name="boom_fl" type="capsule" fromto="0 0 0  0.18  0.18 0.02" size="0.012" mass="0.05"/>
      <geom name="boom_fr" type="capsule" fromto="0 0 0  0.18 -0.18 0.02" size="0.012" mass="0.05"/>
      <geom name="boom_bl" type="capsule" fromto="0 0 0 -0.18  0.18 0.02" size="0.012" mass="0.05"/>
      <geom name="boom_br" type="capsule" fromto="0 0 0 -0.18 -0.18 0.02" size="0.012" mass="0.05"/>
      <geom name="motor_fl" type="cylinder" pos=" 0.18  0.18 0.03" size="0.02 0.014" mass="0.065"/>
      <geom name="motor_fr" type="cylinder" pos=" 0.18 -0.18 0.03" size="0.02 0.014" mass="0.065"/>
      <geom name="motor_bl" type="cylinder" pos="-0.18  0.18 0.03" size="0.02 0.014" mass="0.065"/>
      <geom name="motor_br" type="cylinder" pos="-0.18 -0.18 0.03" size="0.02 0.014" mass="0.065"/>
      <!-- Rotor discs (10-inch propellers, r = 0.127 m): they collide, so touching foliage shows. -->
      <geom name="rotor_disc_fl" type="cylinder" pos=" 0.18  0.18 0.047" size="0.127 0.003" mass="0.012" rgba="0.6 0.6 0.65 0.35"/>
      <geom name="rotor_disc_fr" type="cylinder" pos=" 0.18 -0.18 0.047" size="0.127 0.003" mass="0.012" rgba="0.6 0.6 0.65 0.35"/>
      <geom name="rotor_disc_bl" type="cylinder" pos="-0.18  0.18 0.047" size="0.127 0.003" mass="0.012" rgba="0.6 0.6 0.65 0.35"/>
      <geom name="rotor_disc_br" type="cylinder" pos="-0.18 -0.18 0.047" size="0.127 0.003" mass="0.012" rgba="0.6 0.6 0.65 0.35"/>
      <site name="rotor_fl" pos=" 0.18  0.18 0.047" size="0.01" group="3"/>
      <site name="rotor_fr" pos=" 0.18 -0.18 0.047" size="0.01" group="3"/>
      <site name="rotor_bl" pos="-0.18  0.18 0.047" size="0.01" group="3"/>
      <site name="rotor_br" pos="-0.18 -0.18 0.047" size="0.01" group="3"/>
      <!-- Landing skids, tall enough to clear the arm in its home pose. -->
      <geom name="leg_l" type="capsule" fromto="0 0.09 -0.02 0 0.13 -0.25" size="0.008" mass="0.04"/>
      <geom name="leg_r" type="capsule" fromto="0 -0.09 -0.02 0 -0.13 -0.25" size="0.008" mass="0.04"/>
      <geom name="skid_l" type="capsule" fromto="-0.12 0.13 -0.25 0.12 0.13 -0.25" size="0.01" mass="0.03"/>
      <geom name="skid_r" type="capsule" fromto="-0.12 -0.13 -0.25 0.12 -0.13 -0.25" size="0.01" mass="0.03"/>
      <!-- IMU at the centre plate. -->
      <site name="imu" pos="0 0 0" size="0.01" group="3"/>
      <!-- RGB-D camera (RealSense D435 colour stream: 69 deg horizontal field of view; at
           320x256 that is fovy = 2 atan(tan(34.5 deg) / 1.25) = 57.6 deg), on the front of the
           plate above the arm, pitched down 20 deg so the gripper's workspace is in view. -->
      <geom name="camera_housing" type="box" pos="0.112 0 0.012" size="0.0125 0.045 0.0125" mass="0.07" rgba="0.1 0.1 0.1 1"/>
      <camera name="onboard" pos="0.126 0 0.012" xyaxes="0 -1 0 0.3420 0 0.9397" fovy="57.6"/>

      <!-- Arm: shoulder under the front of the plate; three pitch joints (axis y: positive turns
           the link's +x downward). Reach from the shoulder at full extension: 0.68 m. -->
      <body name="arm_base" pos="0.02 0 -0.055">
        <geom name="shoulder_servo" type="box" size="0.02 0.025 0.018" mass="0.08"/>
        <body name="upper_arm" pos="0 0 0">
          <joint name="shoulder" class="am_servo" range="-0.6 1.9"/>
          <geom name="upper_arm" class="am_link" fromto="0 0 0 0.3 0 0" mass="0.09"/>
          <body name="forearm" pos="0.3 0 0">
            <joint name="elbow" class="am_servo" range="-2.2 2.2"/>
            <geom name="elbow_servo" type="box" size="0.018 0.022 0.016" mass="0.06"/>
            <geom name="forearm" class="am_link" fromto="0 0 0 0.26 0 0" mass="0.07"/>
            <body name="hand" pos="0.26 0 0">
              <joint name="wrist" class="am_servo" range="-1.6 1.6"/>
              <geom name="wrist_servo" type="box" size="0.016 0.02 0.015" mass="0.05"/>
              <geom name="palm" type="box" pos="0.035 0 0" size="0.006 0.055 0.02" mass="0.04"/>
              <!-- Grasp centre between the fingertips' pads. -->
              <site name="grasp_center" pos="0.085 0 0" size="0.008" rgba="1 0 0 0.3" group="3"/>
              <body name="finger_left" pos="0.041 0.05 0">
                <joint name="finger_left" class="am_finger" axis="0 -1 0"/>
                <geom name="finger_left" class="am_finger" pos="0.045 0.003 0" size="0.045 0.003 0.018" mass="0.015"/>
                <site name="pad_left" type="box" pos="0.045 -0.001 0" size="0.045 0.003 0.018" group="3"/>
              </body>
              <body name="finger_right" pos="0.041 -0.05 0">
                <joint name="finger_right" class="am_finger" axis="0 1 0"/>
                <geom name="finger_right" class="am_finger" pos="0.045 -0.003 0" size="0.045 0.003 0.018" mass="0.015"/>
                <site name="pad_right" type="box" pos="0.045 0.001 0" size="0.045 0.003 0.018" group="3"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <!-- The fingers close together: one actuator drives the left finger, the right one follows. -->
    <joint name="finger_coupling" joint1="finger_right" joint2="finger_left" polycoef="0 1 0 0 0"/>
  </equality>

  <contact>
    <exclude body1="vehicle" body2="upper_arm"/>
    <exclude body1="arm_base" body2="upper_arm"/>
    <exclude body1="vehicle" body2="arm_base"/>
    <exclude body1="hand" body2="finger_left"/>
    <exclude body1="hand" body2="finger_right"/>
  </contact>

  <actuator>
    <!-- MuJoCo wants stateless actuators first: the servos, then the rotors with their motor lag. -->
    <!-- Arm servos: position control (rad), torque limits of hobby-grade smart servos (N m). -->
    <position name="shoulder" joint="shoulder" kp="200" ctrlrange="-0.6 1.9" forcerange="-6 6"/>
    <position name="elbow" joint="elbow" kp="150" ctrlrange="-2.2 2.2" forcerange="-4 4"/>
    <position name="wrist" joint="wrist" kp="60" ctrlrange="-1.6 1.6" forcerange="-2 2"/>
    <!-- Gripper: finger travel in m (0 open, 100 mm apart; 0.048 closed), grip force limit 10 N. -->
    <position name="gripper" joint="finger_left" kp="400" ctrlrange="0 0.048" forcerange="-10 10"/>
    <!-- Rotors: ctrl is the commanded thrust (N) of each rotor, 0 to 14 N (thrust-to-weight 2.4).
         fl and br spin clockwise seen from above (reaction torque +z), fr and bl counter-clockwise. -->
    <general name="rotor_fl" class="am_rotor" site="rotor_fl" gear="0 0 1 0 0  0.016"/>
    <general name="rotor_fr" class="am_rotor" site="rotor_fr" gear="0 0 1 0 0 -0.016"/>
    <general name="rotor_bl" class="am_rotor" site="rotor_bl" gear="0 0 1 0 0 -0.016"/>
    <general name="rotor_br" class="am_rotor" site="rotor_br" gear="0 0 1 0 0  0.016"/>
  </actuator>

  <custom>
    <!-- Home pose of the arm (shoulder, elbow, wrist; rad): forward and level, gripper in view of
         the camera. Keyframes cannot live in an included file, so the pose is named here. -->
    <numeric name="vehicle_home_arm" data="0.6 -1.2 0.6"/>
  </custom>

  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <touch name="touch_left" site="pad_left"/>
    <touch name="touch_right" site="pad_right"/>
    <jointpos name="finger_pos" joint="finger_left"/>
  </sensor>
</mujoco>
