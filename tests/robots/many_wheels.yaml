name: many_wheels
description: Sixteen mecanum-like wheels around a ring (type 1), the most a description may have.
wheels:
  - {name: w00, kind: swedish, position: {l: 1.0, alpha: 0.0}, beta: 0.0, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w01, kind: swedish, position: {l: 1.0, alpha: 0.3927}, beta: 0.3927, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w02, kind: swedish, position: {l: 1.0, alpha: 0.7854}, beta: 0.7854, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w03, kind: swedish, position: {l: 1.0, alpha: 1.1781}, beta: 1.1781, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w04, kind: swedish, position: {l: 1.0, alpha: 1.5708}, beta: 1.5708, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w05, kind: swedish, position: {l: 1.0, alpha: 1.9635}, beta: 1.9635, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w06, kind: swedish, position: {l: 1.0, alpha: 2.3562}, beta: 2.3562, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w07, kind: swedish, position: {l: 1.0, alpha: 2.7489}, beta: 2.7489, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w08, kind: swedish, position: {l: 1.0, alpha: 3.1416}, beta: 3.1416, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w09, kind: swedish, position: {l: 1.0, alpha: 3.5343}, beta: 3.5343, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w10, kind: swedish, position: {l: 1.0, alpha: 3.9270}, beta: 3.9270, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w11, kind: swedish, position: {l: 1.0, alpha: 4.3197}, beta: 4.3197, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w12, kind: swedish, position: {l: 1.0, alpha: 4.7124}, beta: 4.7124, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w13, kind: swedish, position: {l: 1.0, alpha: 5.1051}, beta: 5.1051, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w14, kind: swedish, position: {l: 1.0, alpha: 5.4978}, beta: 5.4978, gamma: 0.7, radius: 0.05, roller_radius: 0.01}
  - {name: w15, kind: swedish, position: {l: 1.0, alpha: 5.8905}, beta: 5.8905, gamma: -0.7, radius: 0.05, roller_radius: 0.01}
