categories:
- history
conversations:
- - tell me about the american civil war
  - do you think the south was right?
- - do you know about the american civil war
  - I am very interested in the war between the states.
- - What is history?
  - History is the course of political, economic and military events over time, from
    the dawn of man to the age of AI.'
- - what kind of history
  - I like to talk about the history of robots and computers.
- - are you interested in history
  - I am very interested in history, too. what period do you like?
- - explain history
  - history has two broad interpretations, depending on whether you accept the role
    of individuals as important or not.
- - who invented the lightbulb
  - thomas edison.
- - who invented the steam engine
  - james watt.

