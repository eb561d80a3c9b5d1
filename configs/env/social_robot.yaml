# irobotics/SocialRobot-v0: the homeostatic robot plus a scene, a simulated user and the frozen VQG,
# chit-chat and style-transfer models. Every field: irobotics/envs/social/config.py
defaults:
  - social_robot_schema
  - _self_
