name: on_axle_bicycle
description: A bicycle tracked at its rear wheel (type 4 on axle), front wheel driven.
angles: degrees
wheels:
  - {name: rear, kind: fixed, position: {x: 0, y: 0}, beta: 90, radius: 0.3, driven: false}
  - {name: front, kind: orientable, position: {x: 1.1, y: 0}, beta: 90, radius: 0.3, steering_range: [30, 150]}
