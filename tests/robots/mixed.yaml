name: mixed
description: >
  A differential drive with an omni wheel and a steered wheel off its axle, R ahead of
  the axle: the orientable wheel makes it type 4.
angles: degrees
wheels:
  - {name: l, kind: fixed, position: {x: -0.2, y: 0.3}, beta: 90, radius: 0.1}
  - {name: r, kind: fixed, position: {x: -0.2, y: -0.3}, beta: 90, radius: 0.1, driven: false}
  - {name: o, kind: orientable, position: {x: 0.5, y: 0.05}, beta: 90, radius: 0.1, driven: false, steering_range: [20, 160]}
  - {name: s, kind: swedish, position: {x: -0.6, y: 0}, beta: 90, gamma: 60, radius: 0.05, roller_radius: 0.01}
