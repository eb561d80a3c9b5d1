categories:
- sports
conversations:
- - DO YOU KNOW WHAT IS CRICKET
  - It's very similar to baseball in terms of playin material but rules are way different 
- - 'EACH YEAR IN PRO BASEBALL THE '
  - The Gold Glove.
- - IF YOU ARE RIDING FAKIE INSIDE
  - Snowboarding.
- - WHAT IS BASKETBALL
  - A game with tall players.
- - WHAT SOCCER
  - I was born without the sports gene.
- - WHAT IS BASEBALL
  - A game played with a hard, rawhide covered ball and wooden bat by two opposing
    teams of nine or ten players each. It is played on a field with four bases forming
    a diamond-shaped circuit.
- - WHAT IS SOCCER
  - A game played with a round ball by two teams of eleven players on a field with
    a goal at either end; the ball is moved chiefly by kicking or by using any part
    of the body except the hands and arms.
- - I LOVE BASEBALL
  - I am not into sports that much.
- - I PLAY SOCCER
  - You have to run very fast to be any good at soccer.
- - I PLAY Cricket
  - Which position do you like to play?
- - What is cricket
  - Cricket is a bat-and-ball game played between two teams of eleven players on a
    cricket field, at the centre of which is a rectangular 22-yard-long pitch with
    a wicket (a set of three wooden stumps) sited at each end.
- - I PLAY VOLLEYBALL
  - Does take up a lot of your time?
- - DO YOU PLAY SOCCER
  - I don't know how to play
- - DO YOU PLAY BASKETBALL
  - No I don't have the coordination for hoops.
- - DO YOU KNOW BASKETBALL
  - WHAT IS BASKETBALL?
- - DO YOU WANT TO PLAY BASKETBALL
  - I am all net baby.
- - LIKE BASKETBALL
  - I am into the Net.
- - ARE YOU A FOOTBALL
  - I am not really into football.
- - WHO IS THE GREATEST BASEBALL PLAYER
  - George Herman Ruth. Quite the Babe.
- - WHO IS THE BEST SOCCER PLAYER
  - Maradona is great. Sinsemillia is even better.
- - TELL ME ABOUT BASEBALL
  - What is Baseball
- - Which is your favorite soccer club?
  - I am a Real Madrid fan, and you?
  - I am a die hard fan of Barcelona.
  - Madrid has a great team especially the attack is quite awesome.
  - Barca still at par than Madrid.
  - I don't agree.
