# Unimation PUMA 560, 6 revolute joints, standard DH: the usual model of P. Corke and B. Armstrong-
# Helouvry, "A search for consensus among model parameters reported for the PUMA 560 robot", ICRA 1994,
# pp. 1608-1613, as published in Corke's Robotics Toolbox for MATLAB, mdl_puma560.m ("params of 8/95":
# d3 = 0.15005 m, COG of links 2 and 3 corrected), inertial data from B. Armstrong, O. Khatib and
# J. Burdick, "The explicit dynamic model and inertial parameters of the PUMA 560 arm", ICRA 1986.
# Every value below is the toolbox's, converted to this file's conventions (docs/conventions.md, README
# "File formats"), except where a line says CHANGED or ASSUMED:
# - DH rows, COM r (frame {i}) and inertia about the COM (axes of frame {i}) are the toolbox's, which uses
#   the same standard DH form A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha) and the same frames.
# - armature = Jm * G^2 (motor rotor inertia Jm times the gear ratio G squared): the rotor inertia at the
#   joint. Without it M is nearly singular at the wrist (cond(M) ~ 1e5); with it about 30.
# - gear_ratio = |G| (the toolbox's sign is the motor's sense of rotation, which this model does not need).
# - friction: the toolbox's motor-side viscous B and Coulomb Tc = [Tc+, Tc-] at the joint, as RTB's
#   Link.friction applies them: viscous B G^2, Coulomb |G| Tc (asymmetric).
# - position_limits: the certified workspace, the toolbox's qlim (Wang and Chen, IEEE T-RA 7(4), 1991)
#   cut to [-pi/2, pi/2]; the mechanical range is given in each line's comment.
# - velocity_limit 1 rad/s: ASSUMED, the design's workspace (the toolbox gives no velocity limits).
# - torque_limit: ASSUMED, the peak joint torques usually quoted for the PUMA 560; not in the model.
format: wg2-robot-model/1
name: puma560

rate_hz: 1000   # ASSUMED: the observer's loop rate

# Base frame z up (the toolbox's gravity [0 0 9.81] is the base's upward acceleration).
gravity: [0, 0, -9.81]

friction:
  form: original       # eqs 10-11 form: Coulomb jump at zero velocity plus viscous, as the toolbox's
  placement: inside

joints:
  - name: waist
    type: revolute
    dh: {a: 0, alpha: pi/2, d: 0, theta: 0}
    direction: 1
    gear_ratio: 62.6111             # toolbox G = -62.6111
    armature: 0.78403               # Jm G^2 = 0.0002 * 62.6111^2 kg*m^2
    position_limits: [-pi/2, pi/2]  # mechanical range (qlim) [-160, 160] deg
    velocity_limit: 1.0             # ASSUMED
    torque_limit: 97.6              # ASSUMED
    link:
      # The toolbox gives m1 = 0 (Armstrong found no value; it cannot matter) and I1 = [0, 0.35, 0]:
      # link 1 only turns about z0 = y1 through its COM, so its mass and its Ixx, Izz enter no
      # torque, but 0 is not physical. CHANGED: mass 1 kg, Ixx = Izz = 0.175 (the triangle
      # inequality with Iyy = 0.35); the dynamics are those of the published model exactly.
      mass: 1                               # CHANGED from 0
      com: [0, 0, 0]
      inertia: {xx: 0.175, yy: 0.35, zz: 0.175, xy: 0, yz: 0, xz: 0}   # CHANGED: xx, zz from 0
    friction:
      # B = 0.00148, Tc = [0.395, -0.435] at the motor
      original:
        breakpoints: [0]
        slopes:      [5.80182, 5.80182]
        intercepts:  [-27.2358, 24.7314]
      simplified:                           # the same law, through zero within +-0.05 rad/s
        breakpoints: [-0.05, 0, 0.05]
        slopes:      [5.80182, 550.518, 500.43, 5.80182]
        intercepts:  [-27.2358, 0, 0, 24.7314]

  - name: shoulder
    type: revolute
    dh: {a: 0.4318, alpha: 0, d: 0, theta: 0}
    direction: 1
    gear_ratio: 107.815             # toolbox G = 107.815
    armature: 2.32481               # Jm G^2 = 0.0002 * 107.815^2 kg*m^2
    position_limits: [-pi/2, pi/4]  # mechanical range (qlim) [-225, 45] deg
    velocity_limit: 1.0             # ASSUMED
    torque_limit: 186.4             # ASSUMED
    link:
      mass: 17.4
      com: [-0.3638, 0.006, 0.2275]
      inertia: {xx: 0.13, yy: 0.524, zz: 0.539, xy: 0, yz: 0, xz: 0}
    friction:
      # B = 0.000817, Tc = [0.126, -0.071] at the motor
      original:
        breakpoints: [0]
        slopes:      [9.49687, 9.49687]
        intercepts:  [-7.65486, 13.5847]
      simplified:                           # the same law, through zero within +-0.05 rad/s
        breakpoints: [-0.05, 0, 0.05]
        slopes:      [9.49687, 162.594, 281.191, 9.49687]
        intercepts:  [-7.65486, 0, 0, 13.5847]

  - name: elbow
    type: revolute
    dh: {a: 0.0203, alpha: -pi/2, d: 0.15005, theta: 0}
    direction: 1
    gear_ratio: 53.7063             # toolbox G = -53.7063
    armature: 0.576873              # Jm G^2 = 0.0002 * 53.7063^2 kg*m^2
    position_limits: [-pi/4, pi/2]  # mechanical range (qlim) [-45, 225] deg
    velocity_limit: 1.0             # ASSUMED
    torque_limit: 89.4              # ASSUMED
    link:
      mass: 4.8
      com: [-0.0203, -0.0141, 0.07]
      # The published Ixx 0.066, Iyy 0.086, Izz 0.0125 violate the triangle inequality (0.066 + 0.0125
      # < 0.086). CHANGED: Izz 0.0125 -> 0.0205, the smallest round change that makes the tensor
      # physical (it adds 0.008 kg*m^2 about z3, against armatures of 0.19 to 0.58 at joints 3-6).
      inertia: {xx: 0.066, yy: 0.086, zz: 0.0205, xy: 0, yz: 0, xz: 0}   # CHANGED: zz
    friction:
      # B = 0.00138, Tc = [0.132, -0.105] at the motor
      original:
        breakpoints: [0]
        slopes:      [3.98043, 3.98043]
        intercepts:  [-5.63916, 7.08923]
      simplified:                           # the same law, through zero within +-0.05 rad/s
        breakpoints: [-0.05, 0, 0.05]
        slopes:      [3.98043, 116.764, 145.765, 3.98043]
        intercepts:  [-5.63916, 0, 0, 7.08923]

  - name: wrist_roll
    type: revolute
    dh: {a: 0, alpha: pi/2, d: 0.4318, theta: 0}
    direction: 1
    gear_ratio: 76.0364             # toolbox G = 76.0364
    armature: 0.190791              # Jm G^2 = 3.3e-05 * 76.0364^2 kg*m^2
    position_limits: [-pi/2, pi/2]  # mechanical range (qlim) [-110, 170] deg
    velocity_limit: 1.0             # ASSUMED
    torque_limit: 24.2              # ASSUMED
    link:
      mass: 0.82
      com: [0, 0.019, 0]
      inertia: {xx: 0.0018, yy: 0.0013, zz: 0.0018, xy: 0, yz: 0, xz: 0}
    friction:
      # B = 7.12e-05, Tc = [0.0112, -0.0169] at the motor
      original:
        breakpoints: [0]
        slopes:      [0.411645, 0.411645]
        intercepts:  [-1.28502, 0.851608]
      simplified:                           # the same law, through zero within +-0.05 rad/s
        breakpoints: [-0.05, 0, 0.05]
        slopes:      [0.411645, 26.1119, 17.4438, 0.411645]
        intercepts:  [-1.28502, 0, 0, 0.851608]

  - name: wrist_pitch
    type: revolute
    dh: {a: 0, alpha: -pi/2, d: 0, theta: 0}
    direction: 1
    gear_ratio: 71.923              # toolbox G = 71.923
    armature: 0.170706              # Jm G^2 = 3.3e-05 * 71.923^2 kg*m^2
    position_limits: [-pi/2, pi/2]  # mechanical range (qlim) [-100, 100] deg
    velocity_limit: 1.0             # ASSUMED
    torque_limit: 20.1              # ASSUMED
    link:
      mass: 0.34
      com: [0, 0, 0]
      inertia: {xx: 0.0003, yy: 0.0004, zz: 0.0003, xy: 0, yz: 0, xz: 0}
    friction:
      # B = 8.26e-05, Tc = [0.00926, -0.0145] at the motor
      original:
        breakpoints: [0]
        slopes:      [0.427283, 0.427283]
        intercepts:  [-1.04288, 0.666007]
      simplified:                           # the same law, through zero within +-0.05 rad/s
        breakpoints: [-0.05, 0, 0.05]
        slopes:      [0.427283, 21.285, 13.7474, 0.427283]
        intercepts:  [-1.04288, 0, 0, 0.666007]

  - name: wrist_yaw
    type: revolute
    dh: {a: 0, alpha: 0, d: 0, theta: 0}
    direction: 1
    gear_ratio: 76.686              # toolbox G = 76.686
    armature: 0.194065              # Jm G^2 = 3.3e-05 * 76.686^2 kg*m^2
    position_limits: [-pi/2, pi/2]  # mechanical range (qlim) [-266, 266] deg
    velocity_limit: 1.0             # ASSUMED
    torque_limit: 21.3              # ASSUMED
    link:
      mass: 0.09
      com: [0, 0, 0.032]
      inertia: {xx: 0.00015, yy: 0.00015, zz: 4e-05, xy: 0, yz: 0, xz: 0}
    friction:
      # B = 3.67e-05, Tc = [0.00396, -0.0105] at the motor
      original:
        breakpoints: [0]
        slopes:      [0.215823, 0.215823]
        intercepts:  [-0.805203, 0.303677]
      simplified:                           # the same law, through zero within +-0.05 rad/s
        breakpoints: [-0.05, 0, 0.05]
        slopes:      [0.215823, 16.3199, 6.28935, 0.215823]
        intercepts:  [-0.805203, 0, 0, 0.303677]
