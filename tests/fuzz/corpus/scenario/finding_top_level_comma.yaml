,funnel:
  enabled: true
