name: cautious
description: nervous about the arm; wants slow motions and to be told what comes next
speed: slow
verbosity: informative
adapt: true
responses:                   # how this person really reacts (the planner keeps the domain's model)
  approach_foot:
    pulled_back: {slow: 0.03, medium: 0.25, quick: 0.45}
  insert_shoe:
    scared: {slow: 0.01, medium: 0.15, quick: 0.30}
