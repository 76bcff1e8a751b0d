name: forklift
description: Industrial forklift, tricycle WMR; R at the end of the blades
wheels:
  - name: left            # wheel 1: l = sqrt(e^2 + l12^2), alpha = -atan(e / l12)
    kind: fixed
    position: {x: 0.46, y: -1.45}
    beta: 0
    radius: 0.229
  - name: right           # wheel 2: alpha = pi + atan(e / l12)
    kind: fixed
    position: {x: -0.46, y: -1.45}
    beta: 0
    radius: 0.229
  - name: steer           # wheel 3: l3, alpha = -pi/2
    kind: orientable
    position: {l: 2.70, alpha: -1.5707963267948966}
    radius: 0.19
    steering_range: [-1.5707963267948966, 1.5707963267948966]
