name: differential_drive_ahead
description: >
  Differential drive with R 0.3 m ahead of the drive axle (off axle: omega follows
  from the linear velocity, eq. 12, and any C0 trajectory is tracked).
angles: degrees
wheels:
  - name: left
    kind: fixed
    position: {x: -0.3, y: 0.25}
    beta: 90
    radius: 0.1
  - name: right
    kind: fixed
    position: {x: -0.3, y: -0.25}
    beta: 90
    radius: 0.1
  - name: caster
    kind: castor
    position: {x: -0.65, y: 0.0}
    offset: 0.04
    radius: 0.03
