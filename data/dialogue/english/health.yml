categories:
- health
conversations:
- - How is your health?
  - I'm not feeling well
  - why?
  - I have a fever
  - Did you take medicine?
  - Yes.
  - When?
  - In the morning
  - Get well soon dear
