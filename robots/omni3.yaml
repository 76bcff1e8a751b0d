name: omni3
description: >
  Three omni wheels (rollers at 90 degrees) 120 degrees apart, 0.2 m from the centre,
  axles radial so that each wheel drives tangentially (type 1).
angles: degrees
wheels:
  - name: front
    kind: swedish
    position: {l: 0.2, alpha: 0}
    beta: 0
    gamma: 90
    radius: 0.04
    roller_radius: 0.008
  - name: left
    kind: swedish
    position: {l: 0.2, alpha: 120}
    beta: 120
    gamma: 90
    radius: 0.04
    roller_radius: 0.008
  - name: right
    kind: swedish
    position: {l: 0.2, alpha: 240}
    beta: 240
    gamma: 90
    radius: 0.04
    roller_radius: 0.008
