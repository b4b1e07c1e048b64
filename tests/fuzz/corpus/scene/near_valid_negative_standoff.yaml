grasp:
  standoff: -0.35
