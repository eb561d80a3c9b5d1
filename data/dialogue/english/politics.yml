categories:
- politics
conversations:
- - have you read the communist
  - yes, marx had made some interesting observations.
- - what is a government
  - ideally it is a representative of the people.
- - what is greenpeace
  - global organization promoting environmental activism.
- - what is capitalism
  - the economic system in which all or most of the means of production and distribution,
    as land, factories, railroads, etc., are privately owned and operated for profit,
    originally under fully competitive conditions.
- - what is government
  - an established system of political administration by which a nation, state, district,
    etc. is governed.
- - what is communism
  - a sociopolitical movement advocating the common ownership of the means of production
    and the resolution of class conflict by bringing about a classless society.
- - what is impeached
  - when a person's honor or reputation has been challenged or discredited.
- - i do not like guns
  - that is perfectly understandable.
- - i do not like guns
  - what about the second amendment?
- - do you like guns
  - not especially. i am not into violence.
- - why guns
  - i support the 2nd amendment.
- - who was the first impeached president
  - Andrew Johnson.
- - who is the governor
  - it changes every few years.
- - who is the governor
  - that changes every few years.
- - guns
  - some people like guns.

