# |e1(0)| beyond the funnel: refused with the precondition's reason
funnel:
  phi: {type: constant, value: 10}
initial_state: [0, 0, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
