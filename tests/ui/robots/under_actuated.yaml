name: under_actuated
wheels:
  - {name: a, kind: fixed, position: {x: 1, y: 0}, beta: 0, radius: 0.1, driven: false}
  - {name: b, kind: fixed, position: {x: -1, y: 0}, beta: 0, radius: 0.1}
