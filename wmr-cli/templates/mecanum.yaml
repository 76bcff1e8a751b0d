# A four-wheel mecanum base: it drives in any direction and turns at the same time.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward, Y to the left, Z up (as in ROS). Its origin is
# the point that follows the reference; here the centre of the four wheels. Every
# position is in R, in metres. The format is docs/description.md of the wmr
# repository; the signs of speeds and angles are docs/conventions.md.
#
# The rollers make an X seen from above: gamma = 45 on the front-left and rear-right
# wheels, -45 on the other two, so that the front-left wheel turns at
# (vx - vy - (lx + ly) omega) / r, as WPILib's and ros2_controllers' mecanum
# kinematics have it (lx = 0.25 half the wheelbase, ly = 0.2 half the track).
name: mecanum
description: Four-wheel mecanum base, X forward, R at the centre.
angles: degrees              # every angle in this file is in degrees (default: radians)
wheels:
  - name: front_left
    kind: swedish            # a wheel with free rollers on its rim
    position: {x: 0.25, y: 0.2}  # half the wheelbase ahead, half the track left
    beta: 90                 # axle along Y: phi_dot > 0 drives forward
    gamma: 45                # the rollers' angle to the wheel's plane
    radius: 0.05             # of the wheel, metres
    roller_radius: 0.01      # of the rollers, metres
  - name: front_right
    kind: swedish
    position: {x: 0.25, y: -0.2}
    beta: 90
    gamma: -45
    radius: 0.05
    roller_radius: 0.01
  - name: rear_left
    kind: swedish
    position: {x: -0.25, y: 0.2}
    beta: 90
    gamma: -45
    radius: 0.05
    roller_radius: 0.01
  - name: rear_right
    kind: swedish
    position: {x: -0.25, y: -0.2}
    beta: 90
    gamma: 45
    radius: 0.05
    roller_radius: 0.01
