# How much the speed penalty keeps the robot at each person's preferred speed: 3 penalties x 3 users
# x 20 seeds = 180 episodes in the symbolic world (about 5 s on two workers). Without a penalty the
# planner makes three of the four motions slow for the default and the impatient person (speed_match
# 0.25); from 0.5 on every motion is at the person's preferred speed.
#   tamp sweep domains/shoe_fitting/sweeps/penalty.yaml --backend processes --workers 2 --plot out/penalty.png
name: speed penalty
domain: ../domain.yaml
users: [default, cautious, impatient]
worlds: [symbolic]
seeds: {from: 0, to: 19}
grid:
  preferences.speed.penalty: [0, 0.5, 3]
record: [speeds, speed_match, user_updates]
plot: {y: speed_match, x: preferences.speed.penalty}
zz_bool: !!bool maybe
