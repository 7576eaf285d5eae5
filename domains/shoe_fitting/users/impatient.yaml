name: impatient
description: wants it done quickly, finds talk annoying
speed: quick
verbosity: quiet
adapt: true
responses:                   # tires quickly: slow insertions make this person lower the foot
  insert_shoe:
    tired: {slow: 0.35, medium: 0.12, quick: 0.02}
