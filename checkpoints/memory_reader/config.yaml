l2: 0.0001
steps: 300
train_checks: 730
train_negatives: 1874
labels:
- none
- name
- pet
- home
- likes
- job
encoder: all-MiniLM-L6-v2
