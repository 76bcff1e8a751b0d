# A three-wheel omni base ("kiwi" drive): omni wheels 120 degrees apart, each driving
# tangentially. It drives in any direction and turns at the same time.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward, Y to the left, Z up (as in ROS). Its origin is
# the point that follows the reference; here the centre. Positions are given in polar
# form {l: distance, alpha: angle from X}, in R. The format is docs/description.md of
# the wmr repository; the signs of speeds and angles are docs/conventions.md.
name: omni
description: Three omni wheels 120 degrees apart, 0.2 m from the centre.
angles: degrees              # every angle in this file is in degrees (default: radians)
wheels:
  - name: front
    kind: swedish            # a wheel with free rollers on its rim
    position: {l: 0.2, alpha: 0}  # 0.2 m straight ahead of R
    beta: 0                  # axle pointing at the centre: the wheel rolls tangentially
    gamma: 90                # omni wheel: rollers across the wheel's plane
    radius: 0.04             # of the wheel, metres
    roller_radius: 0.008     # of the rollers, metres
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
