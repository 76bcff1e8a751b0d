name: odd_ranges
description: Three steered wheels with asymmetric and wide ranges (type 5).
wheels:
  - {name: o1, kind: orientable, position: {x: 0.4, y: 0.1}, beta: 0.5, radius: 0.08, steering_range: [-3.5, 0.6]}
  - {name: o2, kind: orientable, position: {x: -0.3, y: 0.3}, beta: 2.0, radius: 0.08, steering_range: [1.0, 7.0]}
  - {name: o3, kind: orientable, position: {x: -0.2, y: -0.35}, radius: 0.1, steering_range: [-1.5707963267948966, 1.5707963267948966], driven: false}
