name: castor_offset
wheels:
  - name: caster
    kind: castor
    position: {x: 0.2, y: 0}
    offset: 0
    radius: 0.05
