name: scared_by_quick
description: >
  Says they want quick motions, but a quick approach makes them pull the foot back almost every
  time (sim-world experiment 3: the executive must learn to slow down).
speed: quick
verbosity: quiet
adapt: true
responses:
  approach_foot:
    pulled_back: {slow: 0.02, medium: 0.05, quick: 0.9}
