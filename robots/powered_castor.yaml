name: powered_castor
description: >
  Omnidirectional robot on two powered castors (drive and steering motors, as in
  Holmberg's design) and one passive castor (type 1).
angles: degrees
wheels:
  - name: left
    kind: castor
    position: {x: 0.2, y: 0.25}
    offset: 0.05
    radius: 0.06
    driven: true
    steered: true
  - name: right
    kind: castor
    position: {x: 0.2, y: -0.25}
    offset: 0.05
    radius: 0.06
    driven: true
    steered: true
  - name: tail
    kind: castor
    position: {x: -0.3, y: 0.0}
    offset: 0.04
    radius: 0.04
