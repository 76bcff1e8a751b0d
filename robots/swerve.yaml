name: swerve
description: >
  Four-module swerve drive (type 5): every wheel steered and driven, unlimited
  steering. Modules at the corners of a 0.6 m square.
angles: degrees
wheels:
  - name: front_left
    kind: orientable
    position: {x: 0.3, y: 0.3}
    beta: 90
    radius: 0.05
  - name: front_right
    kind: orientable
    position: {x: 0.3, y: -0.3}
    beta: 90
    radius: 0.05
  - name: rear_left
    kind: orientable
    position: {x: -0.3, y: 0.3}
    beta: 90
    radius: 0.05
  - name: rear_right
    kind: orientable
    position: {x: -0.3, y: -0.3}
    beta: 90
    radius: 0.05
