name: swerve
description: >
  Four-module swerve drive (type 5): every wheel steered and driven, unlimited
  steering. Modules at the corners of a 0.6 m square. Each module is of the SDS MK4i
  L2 class: drive 6.75:1 and steering 150/7:1 on Falcon 500 motors read in encoder
  counts (2048 per motor revolution); steering encoder zero with the wheel rolling
  forward (beta = 90 degrees), so the steering position is the WPILib module angle;
  coaxial drive: one steering revolution with the drive motor held turns the wheel by
  the bevel stage's 50/14 over the drive ratio, (50/14) / 6.75 = 0.5291 revolutions.
angles: degrees
wheels:
  - name: front_left
    kind: orientable
    position: {x: 0.3, y: 0.3}
    beta: 90
    radius: 0.05
    # The same motors on every module: a YAML anchor here, aliases below.
    actuator: &mk4i
      drive: {ratio: 6.75, unit: counts/s, counts_per_rev: 2048}
      steer: {zero: 90, ratio: 21.428571428571427, unit: counts, counts_per_rev: 2048}
      coupling: 0.5291005291005291
  - name: front_right
    kind: orientable
    position: {x: 0.3, y: -0.3}
    beta: 90
    radius: 0.05
    actuator: *mk4i
  - name: rear_left
    kind: orientable
    position: {x: -0.3, y: 0.3}
    beta: 90
    radius: 0.05
    actuator: *mk4i
  - name: rear_right
    kind: orientable
    position: {x: -0.3, y: -0.3}
    beta: 90
    radius: 0.05
    actuator: *mk4i
