name: steered_castors
description: >
  One steered, driven wheel ahead of R plus two rear castors, one with a hub motor
  (type 3: m = 2 needs two actuated rotations).
angles: degrees
wheels:
  - name: drive
    kind: orientable
    position: {x: 0.4, y: 0.0}
    beta: 90
    radius: 0.1
  - name: left_castor
    kind: castor
    position: {x: -0.2, y: 0.25}
    offset: 0.04
    radius: 0.05
    driven: true
  - name: right_castor
    kind: castor
    position: {x: -0.2, y: -0.25}
    offset: 0.04
    radius: 0.05
