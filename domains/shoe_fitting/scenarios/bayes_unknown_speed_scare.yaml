name: unknown speed - one scare moves the belief to slow (Bayes)
description: >
  The robot does not know this person's speed: its prior favours medium, the person really wants
  slow. A medium approach scares them (they pull the foot back, 0.20 likely for a person who prefers
  slower motions, 0.03 otherwise); Bayes puts 0.62 on slow, the plan is redone and the rest is slow.
  The two-evidence heuristic would wait for a second scare.
domain: ../domain.yaml
user: users/unsure_wants_slow.yaml
world: symbolic
seed: 1
expect:
  goal: reached
  speeds_include: [medium, slow]
  user_updates: {min: 1, max: 1}
  replans: {min: 1, max: 2}
  actions_include: [ask_foot_back]
