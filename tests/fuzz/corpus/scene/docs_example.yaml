chaser:
  body_pose: [0, 0, 0, 0, 0, 0]    # x y z [m], phi theta psi [rad]: the body's reference, held
  start: [0, 0, 0]                 # theta1 psi1 theta2 [rad]
  joint_lower: [-3.14159265358979, -3.14159265358979, -3.14159265358979]
  joint_upper: [3.14159265358979, 3.14159265358979, 3.14159265358979]
target:
  pose: [1.2, 1.9, 0.75, 0, 0, 0]  # origin of T in N [m], roll pitch yaw [rad] (Z-Y-X, as the body)
  parts:                           # in T; replaces the default parts when given
    - name: target_body
      box: [0.8, 0.8, 0.8]         # edge lengths along the part's x, y, z [m]
      center: [0, 0, 0]
      rpy: [0, 0, 0]
    - name: antenna
      cylinder: {radius: 0.05, length: 0.6}   # axis: the part's own z
      center: [0.65, -0.7, -0.15]
      rpy: [1.5707963267949, 0, 0]
grasp:
  point: [0, -0.4, 0]              # in T [m]
  approach: [0, 1, 0]              # direction the gripper moves in onto the point, in T
  standoff: 0.35                   # tip distance from the point at the goal [m]
