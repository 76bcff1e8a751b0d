# A car (Ackermann steering): rear-wheel drive, two steered front wheels.
# Edit the numbers to your robot, then check the file: `wmr inspect THIS_FILE`.
#
# Frame R is the robot's: X forward, Y to the left, Z up (as in ROS). Its origin is
# the point that follows the reference; here the middle of the rear axle. Every
# position is in R, in metres. The format is docs/description.md of the wmr
# repository; the signs of speeds and angles are docs/conventions.md.
name: car
description: Car-like robot, rear-wheel drive, X forward, R at the middle of the rear axle.
angles: degrees              # every angle in this file is in degrees (default: radians)
wheels:
  - name: rear_left
    kind: fixed              # its axle never turns
    position: {x: 0.0, y: 0.75}  # half the track to the left of R
    beta: 90                 # axle along Y: rolls along X, phi_dot > 0 forward
    radius: 0.3              # metres
  - name: rear_right
    kind: fixed
    position: {x: 0.0, y: -0.75}
    beta: 90
    radius: 0.3
  - name: front_left
    kind: orientable         # steered about a vertical axis through its centre
    position: {x: 2.5, y: 0.75}  # the wheelbase ahead of the rear axle
    beta: 90                 # where it starts: straight ahead
    radius: 0.3
    steering_range: [55, 125]  # 90 +/- 35: the steering angle is beta - 90
    driven: false            # rolls freely: the rear wheels drive
    actuator:
      steer: {zero: 90, unit: deg}  # the steering motor reads 0 straight ahead, in degrees
  - name: front_right
    kind: orientable
    position: {x: 2.5, y: -0.75}
    beta: 90
    radius: 0.3
    steering_range: [55, 125]
    driven: false
    actuator:
      steer: {zero: 90, unit: deg}
# limits:                    # optional, each a positive number in SI units
#   steering_rate: 0.8       # rad/s
#   linear_speed: 5.0        # m/s
#   timeout: 0.2             # s
