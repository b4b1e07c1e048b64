format: safedock-reference-1
spline:
  type: quintic-hermite
  names: [x, y, z, phi, theta, psi, theta1, psi1, theta2]
  knots: [0, 10]
  values:
    - [0, 0, 0, 0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0, 0.5, 0.25, -0.5]
  first_derivatives:
    - [0, 0, 0, 0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0, 0, 0, 0]
  second_derivatives:
    - [0, 0, 0, 0, 0, 0, 0, 0, 0]
    - [0, 0, 0, 0, 0, 0, 0, 0, 0]
