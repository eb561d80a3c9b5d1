"""A trained reader of the facts a person tells the robot about themselves and of the questions that ask for them
(:mod:`~irobotics.agents.memory_reader.model`, trained by :mod:`~irobotics.agents.memory_reader.train`); the session
memory (:mod:`irobotics.dialogue.memory`) asks it where its rules find nothing."""
