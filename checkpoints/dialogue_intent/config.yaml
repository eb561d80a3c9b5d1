l2: 0.001
steps: 200
seed: 0
train_questions: 312
labels:
- information_retrieval
- weather
- time
- news
- related_topics
- map
- music
- photo
encoder: all-MiniLM-L6-v2
