name: mecanum
description: >
  Four-wheel mecanum platform (type 1), X forward, rollers at 45 degrees in the usual
  X pattern: a turn drives each wheel with the lever half wheelbase + half track
  (0.25 m + 0.2 m), the front-left wheel at (vx - vy - 0.45 omega) / r.
angles: degrees
wheels:
  - name: front_left
    kind: swedish
    position: {x: 0.25, y: 0.2}
    beta: 90
    gamma: 45
    radius: 0.05
    roller_radius: 0.01
  - name: front_right
    kind: swedish
    position: {x: 0.25, y: -0.2}
    beta: 90
    gamma: -45
    radius: 0.05
    roller_radius: 0.01
  - name: rear_left
    kind: swedish
    position: {x: -0.25, y: 0.2}
    beta: 90
    gamma: -45
    radius: 0.05
    roller_radius: 0.01
  - name: rear_right
    kind: swedish
    position: {x: -0.25, y: -0.2}
    beta: 90
    gamma: 45
    radius: 0.05
    roller_radius: 0.01
