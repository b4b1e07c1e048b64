target:
  pose: [1.2, 1.9, 0.75, 0.1, -0.2, 0.3]
  parts:
    - name: left_panel
      box: [1.5, 0.02, 0.5]
      center: [-1.2, 0, 0]
      rpy: [0, 0, 0]
    - name: mast
      cylinder: {radius: 0.02, length: 1.0}
      center: [0, 0, 0.9]
      rpy: [0, 0, 0]
