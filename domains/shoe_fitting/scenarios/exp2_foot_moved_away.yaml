name: experiment 2 - the foot moves away during the approach; ask for it and resume
description: Seed 002 section VI-B. The robot asks the person to put the foot back, then approaches again.
domain: ../domain.yaml
user: ../users/default.yaml
world: symbolic
seed: 5
events:
  - after: approach_foot
    set:
      - not reachable(right_foot)
      - not near(right_foot)
expect:
  goal: reached
  actions_include: [ask_foot_back, approach_foot, approach_foot]
  informs: present
  outcomes_include: [pulled_back]        # the policy anticipated this outcome: no replan needed
  replans: {max: 4}
  steps: {max: 14}
