chaser:
  start: [0, -1, 0]
target:
  pose: [0, 0, 0, 0, 0, 0]
  parts:
    - {name: wall, box: [0.2, 0.6, 1.2], center: [1.4, 0, 0], rpy: [0, 0, 0]}
grasp:
  point: [3, 0, 0]
  approach: [-1, 0, 0]
  standoff: 0.2
