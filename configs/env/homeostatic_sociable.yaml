# Another personality: narrower desired ranges for the social motivations (acts on them sooner)
# and a user who likes being asked questions.
defaults:
  - homeostatic_schema
  - _self_
desired_upper: [0.6, 0.6, 0.5, 0.55, 0.5, 0.5]
user_positive: [0.0, 0.0, 0.2, 0.3, 0.4, 0.3, 0.0]
user_negative: [0.0, 0.0, 0.05, 0.1, 0.05, 0.05, 0.0]
