name: car
description: >
  Car-like (Ackermann) robot, rear-wheel drive, X forward, R at the midpoint of the
  rear axle (type 4 on axle: tracks paths of continuous curvature). Wheelbase 2.6 m,
  track 1.5 m, front steering +/-35 degrees about straight ahead (beta = 90). Each rear
  wheel has a hub motor behind a 10:1 gear commanded in rpm; the front wheels' angles
  are read on the steering column (16:1), in degrees from straight ahead.
angles: degrees
wheels:
  - name: rear_left
    kind: fixed
    position: {x: 0.0, y: 0.75}
    beta: 90
    radius: 0.31
    actuator: {drive: {ratio: 10, unit: rpm}}
  - name: rear_right
    kind: fixed
    position: {x: 0.0, y: -0.75}
    beta: 90
    radius: 0.31
    actuator: {drive: {ratio: 10, unit: rpm}}
  - name: front_left
    kind: orientable
    position: {x: 2.6, y: 0.75}
    beta: 90
    radius: 0.31
    steering_range: [55, 125]
    driven: false
    actuator: {steer: {zero: 90, ratio: 16, unit: deg}}
  - name: front_right
    kind: orientable
    position: {x: 2.6, y: -0.75}
    beta: 90
    radius: 0.31
    steering_range: [55, 125]
    driven: false
    actuator: {steer: {zero: 90, ratio: 16, unit: deg}}
limits:
  wheel_speed: 30.0          # rad/s, about 33 km/h on 0.31 m tyres
  wheel_acceleration: 12.0   # rad/s^2
  steering_rate: 0.8         # rad/s at the front wheels
  linear_speed: 8.0          # m/s
  angular_speed: 0.8         # rad/s
  linear_acceleration: 3.0   # m/s^2
  angular_acceleration: 1.5  # rad/s^2
  linear_jerk: 10.0          # m/s^3
  timeout: 0.2               # s without a fresh reference: brake to a stop
