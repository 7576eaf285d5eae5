name: informs as steps - the cautious person is told before every motion
description: >
  The same person and seed as pref_cautious_slow_informative, in the variant that announces motions
  with inform_next steps instead of the verbosity flag: every motion follows an inform, none is
  unannounced, and the fit takes twice the steps.
domain: ../inform_steps.yaml
user: ../users/cautious.yaml
world: symbolic
seed: 12
expect:
  goal: reached
  actions_include: [inform_next, grasp_shoe, inform_next, approach_foot, inform_next, insert_shoe, inform_next, release_shoe]
  speeds: [slow]
  steps: {max: 16}
