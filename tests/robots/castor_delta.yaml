name: castor_delta
description: Powered castors with non-zero delta and a negative offset (type 1).
angles: degrees
wheels:
  - {name: a, kind: castor, position: {l: 0.3, alpha: 10}, offset: -0.05, delta: 30, beta: 15, radius: 0.05, driven: true, steered: true}
  - {name: b, kind: castor, position: {l: 0.3, alpha: 130}, offset: 0.05, delta: -20, radius: 0.05, driven: true}
  - {name: c, kind: castor, position: {l: 0.25, alpha: 250}, offset: 0.07, radius: 0.04, steered: true}
