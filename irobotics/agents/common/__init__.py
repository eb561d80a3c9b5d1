"""Pieces shared by several agents of Wu et al., iRobotics 2(3) 2019: the Gumbel-softmax relaxation, the TextCNN,
the vocabulary, the BLEU wrapper, the resumable training loop (text style transfer, Sections II-B / III-C, and
visual question generation, Sections II-C / III-D) and the stable-baselines3 helpers (the homeostatic DQN
baseline and the omni-robot SAC residual)."""
