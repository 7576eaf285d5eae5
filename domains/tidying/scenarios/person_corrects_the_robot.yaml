name: the person corrects the robot and says so; the profile learns it and the robot replans
description: >
  After the robot's first placement the person moves the pink block to the bottom-left corner and
  says "this is not tidy": the placement the robot produced is labelled bad, the profile is
  refitted, and the robot replans with it. The refitted profile is kept in the person's profile, so
  the second visit starts from it. The person likes a slow robot that announces its moves.
domain: ../domain.yaml
user: ../users/top_right_slow_informative.yaml
world: symbolic
seed: 3
visits: 2
events:
  - {after: place, move: {pink_block: [0, 0]}, say: this is not tidy}
expect_first:
  goal: reached
  user_updates: {min: 1}
expect:
  goal: reached
  user_updates: {min: 1}
  replans: {min: 1, max: 3}
  speeds: [slow]
  informs: present
