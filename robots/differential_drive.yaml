name: differential_drive
description: >
  Differential drive, X forward, R at the midpoint of the drive axle (on axle:
  type 2 tracks paths with a continuous tangent angle). A passive castor at the rear.
angles: degrees
wheels:
  - name: left
    kind: fixed
    position: {x: 0.0, y: 0.25}
    beta: 90              # axle along Y: rolls along X, phi_dot > 0 forward
    radius: 0.1
  - name: right
    kind: fixed
    position: {x: 0.0, y: -0.25}
    beta: 90
    radius: 0.1
  - name: caster
    kind: castor
    position: {x: -0.35, y: 0.0}
    offset: 0.04
    radius: 0.03
