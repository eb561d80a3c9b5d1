name: tensorboard
enabled: true
log_every: 1000
