scenario: scenario.yaml
observation: seed
iterations: 2
