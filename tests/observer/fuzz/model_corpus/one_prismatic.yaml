format: wg2-robot-model/1
name: "slide"
rate_hz: 500
gravity: [0, 0, -9.81]
friction: {form: smooth, placement: after}
joints:
  - name: x
    type: prismatic
    dh: {a: 0, alpha: pi/2, d: 0.1, theta: 0}
    direction: -1
    position_limits: [-0.2, 0.3]
    velocity_limit: 0.5
    torque_limit: 40
    link:
      mass: 1.5
      com: [0, 0.01, -0.02]
      inertia: {xx: 0.01, yy: 0.012, zz: 0.015, xy: 0, yz: 0.001, xz: 0}
    friction:
      simplified: {breakpoints: [0], slopes: [1, 1], intercepts: [-0.2, 0.2]}
      smooth: {coulomb: 0.2, stiction: 0.3, stribeck_velocity: 0.05, smoothing_velocity: 0.01, viscous: 1}
