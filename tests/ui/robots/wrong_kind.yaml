name: wrong_kind
wheels:
  - name: a
    kind: caster
    position: {x: 0, y: 0.3}
    offset: 0.1
    radius: 0.1
