name: never_complies
description: once the foot is off the rest, this person never puts it back (a dead end for any policy)
speed: medium
verbosity: informative
adapt: true
responses:
  approach_foot:
    pulled_back: 0.6
  ask_foot_back:
    complied: 0.0
