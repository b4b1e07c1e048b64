# The paper's scenario, guarded by the worked user filter (examples/user_filter).
safety_filter:
  kind: joint_pd
  kp: 4    # [1/s^2]
  kd: 4    # [1/s]
