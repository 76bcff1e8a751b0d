name: swedish_gamma
angles: degrees
wheels:
  - name: mec
    kind: swedish
    position: {x: 0.2, y: 0.2}
    beta: 90
    gamma: 0
    radius: 0.05
    roller_radius: 0.01
