# A four-wheel skid-steer base: fixed wheels on two parallel axles, turning by skidding.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward, Y to the left, Z up (as in ROS). Its origin is
# the point that follows the reference; here the centre of the four wheels. Every
# position is in R, in metres. The format is docs/description.md of the wmr
# repository; the signs of speeds and angles are docs/conventions.md.
name: skid_steer
description: Four-wheel skid-steer base, X forward, R at the centre of the wheels.
angles: degrees              # every angle in this file is in degrees (default: radians)
skid_steer:
  icr_factor: 1              # 1: the ideal model; a real base turns as if its
                             # track were wider (about 1.4 to 2): measure it on your floor
                             # (`wmr calibrate` fits it to a logged run)
wheels:
  - name: front_left
    kind: fixed              # every wheel of a skid-steer base is fixed
    position: {x: 0.25, y: 0.3}  # half the wheelbase ahead, half the track left
    beta: 90                 # every axle parallel, along Y: phi_dot > 0 forward
    radius: 0.165            # metres
  - name: front_right
    kind: fixed
    position: {x: 0.25, y: -0.3}
    beta: 90
    radius: 0.165
  - name: rear_left
    kind: fixed
    position: {x: -0.25, y: 0.3}
    beta: 90
    radius: 0.165
  - name: rear_right
    kind: fixed
    position: {x: -0.25, y: -0.3}
    beta: 90
    radius: 0.165
