name: in pybullet, ben (sore wrist) takes the stabilised part away - the stalled hold is recognised as a rejection and the arm goes home
domain: ../domain.yaml
user: ../users/ben_sore.yaml
world: sim
seed: 21
visits: 3
expect:
  goal: reached
  actions_include: [hold_part]
  outcomes_include: [rejected, helped]
  failed_steps: {max: 0}
