name: bicycle
description: >
  Bicycle model, rear-wheel drive, X forward, R midway between the wheels (type 4 off
  axle: omega follows from eq. 12). Wheelbase 1.0 m, steering +/-60 degrees.
angles: degrees
wheels:
  - name: rear
    kind: fixed
    position: {x: -0.5, y: 0.0}
    beta: 90
    radius: 0.33
  - name: front
    kind: orientable
    position: {x: 0.5, y: 0.0}
    beta: 90
    radius: 0.33
    steering_range: [30, 150]
    driven: false
