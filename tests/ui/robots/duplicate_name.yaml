name: duplicate_name
wheels:
  - {name: a, kind: fixed, position: {x: 1, y: 0}, beta: 0, radius: 0.1}
  - {name: a, kind: fixed, position: {x: -1, y: 0}, beta: 0, radius: 0.1}
