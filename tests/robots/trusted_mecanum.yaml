name: trusted_mecanum
description: >
  A mecanum base with one worn wheel: the odometry trusts its readings a third of the
  others' (odometry_deviation).
angles: degrees
wheels:
  - {name: fl, kind: swedish, position: {x: 0.25, y: 0.2}, beta: 90, gamma: 45, radius: 0.05, roller_radius: 0.01, odometry_deviation: 0.02}
  - {name: fr, kind: swedish, position: {x: 0.25, y: -0.2}, beta: 90, gamma: -45, radius: 0.05, roller_radius: 0.01, odometry_deviation: 0.02}
  - {name: rl, kind: swedish, position: {x: -0.25, y: 0.2}, beta: 90, gamma: -45, radius: 0.05, roller_radius: 0.01, odometry_deviation: 0.06}
  - {name: rr, kind: swedish, position: {x: -0.25, y: -0.2}, beta: 90, gamma: 45, radius: 0.05, roller_radius: 0.01, odometry_deviation: 0.02}
