iterations: 2
learnin_rate: 0.1
