name: in pybullet, ben (sore wrist) takes the stabilised part away - the stalled hold is recognised as a rejection and the arm goes home
domain: ../domain.yaml
user: ../users/ben_sore.yaml
world: sim
known_failure: "issue 13: after ben (sore wrist) takes the part away, the arm's way home starts 1.1 cm from his hand and the safety monitor stops it at t = 0.08 s; a stop now ends the step (the old code ignored a stop on the way home and left the arm stopped beside the hand, so this scenario passed by hiding it); fix, open: retreat from the hold first (a vertical rise, the hand on the part an allowed contact)"
seed: 21
visits: 3
expect:
  goal: reached
  actions_include: [hold_part]
  outcomes_include: [rejected, helped]
  failed_steps: {max: 0}
