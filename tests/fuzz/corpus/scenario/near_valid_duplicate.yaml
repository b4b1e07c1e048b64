horizon: 60.0
horizon: 30
