agent:
  name: person_emotion
  lr: 0.03
  weight_decay: 0.01
  epochs: 300
  dev_every: 10
  balance: 0.5
labels:
- negative
- neutral
- positive
