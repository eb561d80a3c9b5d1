"""The part of the social robot a person touches (Wu et al. 2019, Section III-C, Fig. 2): the dialogue manager, the QA
bot and the chit-chat in the robot's mood (:mod:`~irobotics.apps.robot`), behind a web page for the robot's touch pad
(:mod:`~irobotics.apps.server`, started by ``python -m irobotics.apps.serve``) and a terminal chat
(``python -m irobotics.apps.chat``). Nothing in the project imports this package."""
