# The person's emotion (eq. 4's beta): softmax regression on MiniLM + VADER features.
# Every field: irobotics/agents/chitchat/emotion.py (EmotionConfig)
defaults:
  - person_emotion_schema
  - _self_
