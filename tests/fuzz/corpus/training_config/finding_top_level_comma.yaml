,iterations: 2
learning_rate: 0.1
