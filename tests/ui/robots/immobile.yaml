name: immobile
wheels:
  - {name: a, kind: fixed, position: {x: 0, y: 1}, beta: 0, radius: 0.1}
  - {name: b, kind: fixed, position: {x: 1, y: 0}, beta: 0, radius: 0.1}
  - {name: c, kind: fixed, position: {x: 0, y: -1}, beta: 0.3, radius: 0.1}
