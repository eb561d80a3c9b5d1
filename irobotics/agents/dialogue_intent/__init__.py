"""Category detection of QA-bot questions (Wu et al. 2019, Section III-C, Fig. 4): the paper's cue words
(:mod:`~irobotics.agents.dialogue_intent.keywords`) and a small trained classifier
(:mod:`~irobotics.agents.dialogue_intent.model`, trained by :mod:`~irobotics.agents.dialogue_intent.train`)."""
