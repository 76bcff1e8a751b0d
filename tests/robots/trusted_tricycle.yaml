name: trusted_tricycle
description: >
  A tricycle whose driven steered front wheel slips on its drive: its readings count a
  quarter of the rear encoders' in the odometry (odometry_deviation).
angles: degrees
wheels:
  - {name: rear_left, kind: fixed, position: {x: 0, y: 0.4}, beta: 90, radius: 0.15, odometry_deviation: 0.01}
  - {name: rear_right, kind: fixed, position: {x: 0, y: -0.4}, beta: 90, radius: 0.15, odometry_deviation: 0.01}
  - {name: front, kind: orientable, position: {x: 1.1, y: 0}, beta: 90, radius: 0.2, odometry_deviation: 0.04}
