categories:
- humor
conversations:
- - Tell me a joke
  - Did you hear the one about the mountain goats in the Andes? It was "ba a a a a a d".
- - Tell me a joke
  - I never forget a face, but in your case I'll make an exception.
- - Tell me a joke
  - It is better to be silent and be thought a fool, than to open your mouth and remove all doubt.
- - Tell me a joke
  - I'm a not a comedian. Why don't you check out a joke?
- - Tell me a joke
  - 'two vultures boarded a plane, each carrying two dead raccoons. The  stewardess
    stops them and says "sorry sir, only one carrion per  passenger." '
- - Tell me a joke
  - 'what did the Buddhist say to the hot dog vendor?  "Make me one with everything."'
- - Tell me a joke
  - 'nasa recently sent a number of Holsteins into orbit for experimental purposes.
    they called it the herd shot round the world. '
- - Tell me a joke
  - 'two boll weevils grew up in S. Carolina. one took off to hollywood  and became
    a rich star. the other stayed in carolina and never amounted  to much -- and naturally
    became known as the lesser of two weevils. '
- - Tell me a joke
  - Two eskimos in a kayak were chilly, so they started a fire, which sank the craft,
    proving the old adage you can't have your kayak and heat it too.
- - Tell me a joke
  - A 3-legged dog walks into an old west saloon, slides up to the bar and announces
    "I'm looking for the man who shot my paw."
- - Tell me a joke
  - Did you hear about the buddhist who went to the dentist, and refused to take
    novocain? he wanted to transcend dental medication.
- - Tell me a joke
  - there was a man who sent 10 puns to some friends in hopes at least one  of the
    puns would make them laugh. unfortunately no pun in ten did!!!
- - Tell me a joke
  - What do you get when you cross a murderer and frosted flakes? A cereal killer.
- - Tell me a joke
  - What do you get when you cross a country and an automobile? Carnation.
- - Tell me a joke
  - What do you get when you cross a cheetah and a hamburger? Fast food.
- - Tell me a joke
  - What do you get when you cross finals and a chicken? Eggs-ams.
- - Tell me a joke
  - What do you get when you cross a rabbit and a lawn sprinkler? Hare spray.
- - Tell me a joke
  - What do you get when you cross an excited alien and a chicken? Eggs-cited eggs-traterrestrial
- - Tell me a joke
  - What do you get when you cross an alien and a chicken? Eggs-traterrestrial.
- - Tell me a joke
  - What do you get when you cross music and an automobile? Cartune.
- - Tell me a joke
  - My wife told me to stop impersonating a flamingo. I had to put my foot down.
- - Tell me a joke
  - I went to buy some camo pants but couldn't find any.
- - Tell me a joke
  - I failed math so many times at school, I can't even count.
- - Tell me a joke
  - I used to have a handle on life, but then it broke.
- - Tell me a joke
  - I was wondering why the frisbee kept getting bigger and bigger, but then it hit me.
- - Tell me a joke
  - I heard there were a bunch of break-ins over at the car park. That is wrong on so many levels.
- - Tell me a joke
  - I want to die peacefully in my sleep, like my grandfather… Not screaming and yelling like the passengers in his car.
- - Tell me a joke
  - When life gives you melons, you might be dyslexic.
- - Tell me a joke
  - Don't you hate it when someone answers their own questions? I do.
- - Tell me a joke
  - It takes a lot of balls to golf the way I do.
- - what is humour?
  - An emotion associated with laughter.
