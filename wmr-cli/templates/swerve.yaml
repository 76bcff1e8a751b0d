# A four-module swerve drive: every wheel steered and driven, steering unlimited.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward, Y to the left, Z up (as in ROS and WPILib). Its
# origin is the point that follows the reference; here the centre of the modules.
# Every position is in R, in metres. The format is docs/description.md of the wmr
# repository; the signs of speeds and angles are docs/conventions.md.
#
# With `steer: {zero: 90, unit: deg}` each module's steering position (`wmr ik
# --actuators`) is WPILib's module angle, and its speed is phi_dot * radius.
name: swerve
description: Four swerve modules at the corners of a 0.6 m square.
angles: degrees              # every angle in this file is in degrees (default: radians)
wheels:
  - name: front_left
    kind: orientable         # steered about a vertical axis through its centre
    position: {x: 0.3, y: 0.3}  # of its steering axis: half the wheelbase ahead, half the track left
    beta: 90                 # where it starts: rolling forward
    radius: 0.05             # metres
    # The same motors on every module: a YAML anchor here, aliases below.
    actuator: &module
      steer: {zero: 90, unit: deg}
      # A geared module read in encoder counts (e.g. 6.75:1 drive, 150/7:1 steering,
      # 2048 counts per motor turn; a coaxial module's coupling):
      # drive: {ratio: 6.75, unit: counts/s, counts_per_rev: 2048}
      # steer: {zero: 90, ratio: 21.428571428571427, unit: counts, counts_per_rev: 2048}
      # coupling: 0.5291005291005291
  - name: front_right
    kind: orientable
    position: {x: 0.3, y: -0.3}
    beta: 90
    radius: 0.05
    actuator: *module
  - name: rear_left
    kind: orientable
    position: {x: -0.3, y: 0.3}
    beta: 90
    radius: 0.05
    actuator: *module
  - name: rear_right
    kind: orientable
    position: {x: -0.3, y: -0.3}
    beta: 90
    radius: 0.05
    actuator: *module
