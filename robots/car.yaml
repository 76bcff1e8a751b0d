name: car
description: >
  Car-like (Ackermann) robot, rear-wheel drive, X forward, R at the midpoint of the
  rear axle (type 4 on axle: tracks paths of continuous curvature). Wheelbase 2.6 m,
  track 1.5 m, front steering +/-35 degrees about straight ahead (beta = 90).
angles: degrees
wheels:
  - name: rear_left
    kind: fixed
    position: {x: 0.0, y: 0.75}
    beta: 90
    radius: 0.31
  - name: rear_right
    kind: fixed
    position: {x: 0.0, y: -0.75}
    beta: 90
    radius: 0.31
  - name: front_left
    kind: orientable
    position: {x: 2.6, y: 0.75}
    beta: 90
    radius: 0.31
    steering_range: [55, 125]
    driven: false
  - name: front_right
    kind: orientable
    position: {x: 2.6, y: -0.75}
    beta: 90
    radius: 0.31
    steering_range: [55, 125]
    driven: false
