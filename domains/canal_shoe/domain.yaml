# Canal et al.'s own shoe-fitting model, transcribed from the RDDL domain, instance and preference
# rules published with their PROST-based planner (gerardcanal/SoPS: domains/shoe_fitting_domain.rddl,
# shoe_fitting_instance.rddl, shoe.pref): two shoes for two feet, deterministic motions, informs as
# steps of their own (at most one between two motions), GOAL_REWARD 50, horizon 16, undiscounted.
#
# Names follow the RDDL: speed levels are Canal's t_threelevel (tl_unknown is a level there: the
# person's speed may be unknown, and a motion may run at the "unknown" speed, which the motion layer
# treats as nominal); the information-providing preference is t_infoprov. Canal's force and motor-
# ability preferences, left unknown in his instance, are left out: every rule that uses them then
# never fires (tests/symbolic/test_canal_shoe.py checks this against the full model). requestReachable
# and requestVisible are left out too: both feet start reachable and visible and no action changes that.
domain: canal_shoe
kind: symbolic
description: Canal's PROST shoe-fitting model (two feet) with his preference rules, horizon 16

types: [foot, shoe]
objects:
  shoe: [left_shoe, right_shoe]
  foot: [left_foot, right_foot]

predicates:
  correct_shoe: [shoe, foot]     # which shoe goes on which foot (static)
  shoe_grasped: [shoe]
  shoe_fitted: [shoe, foot]
  close_to_foot: [foot]
  foot_reachable: [foot]
  foot_visible: [foot]
  interacted: []                 # the robot has spoken since the last motion
  goal_reached: []

preferences:                     # Canal's rules carry every bonus and penalty, so eq. (1)'s penalties are 0
  speed: {levels: [tl_unknown, low, med, high], penalty: 0,
          duration_factors: {tl_unknown: 1.0, low: 1.6, med: 1.0, high: 0.6}}
  verbosity: {levels: [quiet], penalty: 0, informs: none}   # informs are actions, not a flag on motions
  information: {levels: [ip_unknown, ip_wneeded, ip_randomly, ip_always, ip_never]}   # p_information_providing

horizon: 16
goal_reward: 50                  # GOAL_REWARD, paid by the step that reaches the goal

actions:
  grasp_shoe:
    params: {s: shoe}
    primitive: grasp_shoe
    pre:
      - not goal_reached
      - not shoe_grasped(left_shoe)
      - not shoe_grasped(right_shoe)
      - not shoe_fitted(s, left_foot)
      - not shoe_fitted(s, right_foot)
    outcomes:
      - {name: grasped, p: 1, add: [shoe_grasped(s)], del: [interacted]}
    reward:
      - {if: {speed: match}, r: 10}
      - {if: {user.speed: tl_unknown}, r: 10}
      - r: -1

  approach_top:                  # first of the five approaches: it alone has a rule without motor ability
    params: {f: foot, s: shoe}
    primitive: {name: approach_top, frames: {target: f}}
    pre: &approach
      - not goal_reached
      - foot_reachable(f)
      - not close_to_foot(f)
      - shoe_grasped(s)
      - correct_shoe(s, f)
    outcomes: &approached
      - {name: close, p: 1, add: [close_to_foot(f)], del: [interacted]}
    reward:
      - {if: {speed: low, user.speed: low}, r: 5}
      - {if: {speed: mismatch}, r: -3}
      - r: -1

  approach_left:                 # +5 only for a low-mobility left foot (motor preferences: unknown here)
    params: {f: foot, s: shoe}
    primitive: {name: approach_left, frames: {target: f}}
    pre: *approach
    outcomes: *approached
    reward: &approach_reward
      - {if: {speed: mismatch}, r: -3}
      - r: -1

  approach_right:
    params: {f: foot, s: shoe}
    primitive: {name: approach_right, frames: {target: f}}
    pre: *approach
    outcomes: *approached
    reward: *approach_reward

  approach_center:
    params: {f: foot, s: shoe}
    primitive: {name: approach_center, frames: {target: f}}
    pre: *approach
    outcomes: *approached
    reward: *approach_reward

  approach_bottom:
    params: {f: foot, s: shoe}
    primitive: {name: approach_bottom, frames: {target: f}}
    pre: *approach
    outcomes: *approached
    reward: *approach_reward

  insert_straight:
    params: {s: shoe, f: foot}
    primitive: {name: insert_straight, frames: {target: f}}
    pre: &insert
      - not goal_reached
      - close_to_foot(f)
      - foot_reachable(f)
      - not shoe_fitted(s, f)
      - shoe_grasped(s)
      - correct_shoe(s, f)
    outcomes: &inserted
      - {name: fitted, p: 1, add: ["shoe_fitted(s, f)"], del: [interacted]}
    reward: &known_speed_mismatch      # a mismatch costs only when the person's speed is known
      - {if: {speed: mismatch, user.speed: [low, med, high]}, r: -3}
      - r: -1

  insert_curved:
    params: {s: shoe, f: foot}
    primitive: {name: insert_curved, frames: {target: f}}
    pre: *insert
    outcomes: *inserted
    reward: *known_speed_mismatch

  insert_right:
    params: {s: shoe, f: foot}
    primitive: {name: insert_right, frames: {target: f}}
    pre: *insert
    outcomes: *inserted
    reward: *known_speed_mismatch

  insert_left:
    params: {s: shoe, f: foot}
    primitive: {name: insert_left, frames: {target: f}}
    pre: *insert
    outcomes: *inserted
    reward: *known_speed_mismatch

  release_simple:
    params: {s: shoe, f: foot}
    primitive: {name: release_simple, frames: {target: f}}
    pre: &release
      - not goal_reached
      - shoe_grasped(s)
      - shoe_fitted(s, f)
      - foot_reachable(f)
    outcomes: &released
      - {name: released, p: 1, del: [shoe_grasped(s), close_to_foot(f), interacted]}
    reward: *known_speed_mismatch

  release_push:
    params: {s: shoe, f: foot}
    primitive: {name: release_push, frames: {target: f}}
    pre: *release
    outcomes: *released
    reward: *known_speed_mismatch

  inform:                        # a step of its own; at most one between two motions (interacted)
    speech: "Next I am going to help you with your shoe."
    pre:
      - not goal_reached
      - not interacted
    outcomes:
      - {name: informed, p: 1, add: [interacted]}
    reward:
      - {if: {user.information: ip_always}, r: 15}
      - {if: {user.information: ip_randomly}, r: 0}
      - {if: {user.information: ip_never}, r: -3}
      - {if: {user.information: ip_wneeded, user.speed: high}, r: -3}
      - r: -1

  finish:                        # Canal's goal action: claims the goal once both shoes are on and let go
    speech: "Both shoes are on."
    pre:
      - not goal_reached
      - or:
          - ["shoe_fitted(left_shoe, left_foot)", not shoe_grasped(left_shoe)]
          - ["shoe_fitted(right_shoe, left_foot)", not shoe_grasped(right_shoe)]
      - or:
          - ["shoe_fitted(left_shoe, right_foot)", not shoe_grasped(left_shoe)]
          - ["shoe_fitted(right_shoe, right_foot)", not shoe_grasped(right_shoe)]
    outcomes:
      - {name: done, p: 1, add: [goal_reached]}
    reward: 0

init:
  - correct_shoe(left_shoe, left_foot)
  - correct_shoe(right_shoe, right_foot)
  - foot_reachable(left_foot)
  - foot_reachable(right_foot)
  - foot_visible(left_foot)
  - foot_visible(right_foot)

goal:
  - goal_reached

limits: {max_steps: 16}
