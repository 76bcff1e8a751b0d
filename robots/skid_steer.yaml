name: skid_steer
description: >
  Four-wheel skid-steer base of the Clearpath Husky class (type 2 by the ICR model): X
  forward, R at the centre of the four wheels; wheelbase 0.512 m, track 0.5708 m,
  wheels of 0.1651 m (13 in tyres), positions as in the Husky's URDF. It turns by
  skidding: the treads' instantaneous centres of rotation lie further out than the
  wheels (Mandow et al., IROS 2007), icr_factor CHI = 1.875: the multiplier Clearpath's
  husky_control (ROS 1 branches) applies to the track read from the URDF, i.e. an
  effective track of 1.07 m. Measure it on your own floor (`wmr calibrate` fits it to a
  logged run).
angles: degrees
skid_steer: {icr_factor: 1.875}
wheels:
  - {name: front_left, kind: fixed, position: {x: 0.256, y: 0.2854}, beta: 90, radius: 0.1651}
  - {name: front_right, kind: fixed, position: {x: 0.256, y: -0.2854}, beta: 90, radius: 0.1651}
  - {name: rear_left, kind: fixed, position: {x: -0.256, y: 0.2854}, beta: 90, radius: 0.1651}
  - {name: rear_right, kind: fixed, position: {x: -0.256, y: -0.2854}, beta: 90, radius: 0.1651}
limits:
  linear_speed: 1.0     # m/s, the Husky's top speed
  angular_speed: 2.0    # rad/s
  linear_acceleration: 3.0
  angular_acceleration: 6.0
  timeout: 0.25
