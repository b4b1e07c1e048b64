target:
  parts:
    - name: a
      box: [1, 1, 1]
      cylinder: {radius: 1, length: 1}
