name: pinned_parallel
wheels:
  - {name: fl, kind: fixed, position: {x: 0.3, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}
  - {name: rl, kind: fixed, position: {x: -0.3, y: 0.3}, beta: 1.5707963267948966, radius: 0.1}
