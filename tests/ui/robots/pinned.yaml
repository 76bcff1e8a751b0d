name: pinned
wheels:
  - {name: a, kind: fixed, position: {x: 0, y: 1}, beta: 0, radius: 0.1}
  - {name: b, kind: fixed, position: {x: 1, y: 0}, beta: 1.5707963267948966, radius: 0.1}
