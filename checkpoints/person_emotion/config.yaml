agent:
  name: person_emotion
  lr: 0.003
  weight_decay: 0.01
  epochs: 300
  dev_every: 10
labels:
- negative
- neutral
- positive
