name: centre_steered
description: >
  One steered, driven wheel at the origin of R plus three castors, one with a hub
  motor (type 3 with the orientable wheel at the origin: eqs. 36, 37).
angles: degrees
wheels:
  - name: drive
    kind: orientable
    position: {x: 0.0, y: 0.0}
    beta: 90
    radius: 0.1
  - name: front_castor
    kind: castor
    position: {l: 0.3, alpha: 0}
    offset: 0.04
    radius: 0.05
    driven: true
  - name: left_castor
    kind: castor
    position: {l: 0.3, alpha: 120}
    offset: 0.04
    radius: 0.05
  - name: right_castor
    kind: castor
    position: {l: 0.3, alpha: 240}
    offset: 0.04
    radius: 0.05
