# A three-wheel forklift (a tricycle): two fixed drive wheels at the front, one steered
# wheel at the rear, as in the example of Gracia and Tornero's paper.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward (towards the forks), Y to the left, Z up (as in
# ROS). Its origin is the point that follows the reference; here the end of the
# blades, 1.45 m ahead of the drive axle. Every position is in R, in metres. The
# format is docs/description.md of the wmr repository; the signs of speeds and angles
# are docs/conventions.md.
name: forklift
description: Three-wheel forklift, X forward, R at the end of the blades.
angles: degrees              # every angle in this file is in degrees (default: radians)
wheels:
  - name: left
    kind: fixed              # its axle never turns
    position: {x: -1.45, y: 0.46}  # the drive axle, half the tread to the left
    beta: 90                 # axle along Y: rolls along X, phi_dot > 0 forward
    radius: 0.229            # metres
  - name: right
    kind: fixed
    position: {x: -1.45, y: -0.46}
    beta: 90
    radius: 0.229
  - name: steer
    kind: orientable         # steered about a vertical axis through its centre
    position: {x: -2.70, y: 0.0}  # under the counterweight, 1.25 m behind the axle
    radius: 0.19
    steering_range: [0, 180] # 90 +/- 90; it starts in the middle, straight ahead
    driven: false            # rolls freely: the front wheels drive
