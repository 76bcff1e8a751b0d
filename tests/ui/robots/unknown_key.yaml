name: unknown_key
wheels:
  - name: a
    kind: fixed
    position: {x: 0, y: 0.3}
    beta: 1.5707963267948966
    radius: 0.1
    radious: 0.1
