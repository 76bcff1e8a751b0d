name: bad_number
wheels:
  - name: a
    kind: swedish
    position: {x: 0, y: 0.3}
    beta: 0
    gamma: 0.7
    roller_radius: .nan
    radius: ten
