# A differential drive: two driven wheels on one axle, a passive castor behind.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward, Y to the left, Z up (as in ROS). Its origin is
# the point that follows the reference; here the middle of the drive axle. Every
# position is in R, in metres. The format is docs/description.md of the wmr
# repository; the signs of speeds and angles are docs/conventions.md.
name: differential
description: Differential drive, X forward, R at the middle of the drive axle.
angles: degrees              # every angle in this file is in degrees (default: radians)
wheels:
  - name: left
    kind: fixed              # its axle never turns
    position: {x: 0.0, y: 0.25}  # half the track to the left of R
    beta: 90                 # axle angle from X: 90 = axle along Y, rolls along X,
                             # phi_dot > 0 moves the robot forward
    radius: 0.1              # metres
    # driven: true           # the default for fixed wheels: phi_dot is commanded
  - name: right
    kind: fixed
    position: {x: 0.0, y: -0.25}
    beta: 90                 # the same axle angle as the left wheel: both roll
                             # forward with phi_dot > 0
    radius: 0.1
  - name: caster
    kind: castor             # a passive swivel wheel (castors default to driven: false)
    position: {x: -0.35, y: 0.0} # of its steering (swivel) axis
    offset: 0.04             # from the swivel axis to the wheel's centre, metres
    radius: 0.03
# limits:                    # optional, each a positive number in SI units
#   wheel_speed: 20.0        # rad/s
#   linear_speed: 1.0        # m/s
#   angular_speed: 2.0       # rad/s
#   timeout: 0.2             # s without a fresh reference: brake to a stop
