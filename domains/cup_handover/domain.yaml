domain: cup_handover
kind: symbolic
description: >
  A robot arm picks a cup from a side table and hands it to a seated person, who takes it from the
  gripper. Written in YAML alone: the person's hand reactions come from the default vocabulary
  (reach_out, withdraw_hand, take_object), the hand-over point is a scene point above the palm, and
  both motions are taught from YAML specs (teach/grasp_cup.yaml, teach/offer_cup.yaml; tamp teach
  SPEC --out demos/NAME): a grasp from above, and the hand-over that lifts the cup, brings it over
  the open hand and lowers it onto the point above the palm.
scene: scene.yaml
allow_outside_paths: true   # the motions reuse ../shoe_fitting/demos (a warning says so)

types: [cup, spot]
objects:
  cup: [cup]
  spot: [cup_spot]           # a point 7 cm above the person's right palm (scene.yaml, person points)

predicates:
  holding: [cup]             # the gripper holds the cup
  at_hand: [cup, spot]       # the cup is at the person's hand (held out by the robot, or taken)
  reachable: [spot]          # the hand is held out in the hand-over workspace

preferences:
  speed: {levels: [slow, medium, quick], penalty: 3, duration_factors: {slow: 1.6, medium: 1.0, quick: 0.6}}
  verbosity: {levels: [informative, quiet], penalty: 2, informs: informative}

primitives:                  # learned by `tamp learn domains/cup_handover`; states: auto chooses K
  grasp_cup: {demos: demos/grasp_cup, model: tp-hsmm}
  offer_cup: {demos: demos/offer_cup, model: tp-hsmm}

actions:
  grasp_cup:
    params: {c: cup}
    primitive: {name: grasp_cup, frames: {target: c}}
    inform: "I am going to pick up your cup."
    pre:
      - not holding(c)
    outcomes:
      - {name: grasped, p: {slow: 0.98, medium: 0.96, quick: 0.92}, add: [holding(c)]}
      - {name: missed, p: rest, why: the gripper missed the cup}
    reward: -1

  offer_cup:
    params: {c: cup, s: spot}
    primitive: {name: offer_cup, frames: {target: s}}   # lift the held cup, over the hand, down onto the point above the palm
    inform: "Here is your cup."
    pre:
      - holding(c)
      - reachable(s)
      - not at_hand(c, s)
    outcomes:
      - {name: arrived, p: rest, add: ["at_hand(c, s)"]}
      - name: hand_withdrawn
        p: {slower: 0.02, match: 0.03, quicker: 0.20}
        del: [reachable(s)]
        why: the person pulls the hand back, startled by a motion quicker than they like
        person: withdraw_hand
    reward: -1

  ask_take:
    params: {c: cup, s: spot}
    speech: "Please take the cup."
    pre:
      - holding(c)
      - at_hand(c, s)
    outcomes:
      - name: took
        p: 0.85
        del: [holding(c), reachable(s)]
        why: the person takes hold of the cup, the gripper lets go, and the hand comes back with it
        person: take_object
      - {name: ignored, p: rest, why: the person does not take the cup}
    reward: -1

  ask_hand_out:
    params: {s: spot}
    speech: "Could you hold out your hand, please?"
    pre:
      - not reachable(s)
    outcomes:
      - {name: complied, p: 0.85, add: [reachable(s)], why: the person holds the hand out again, person: reach_out}
      - {name: ignored, p: rest, why: the person keeps the hand back}
    reward: -1

sensing:                     # how the sim world computes each predicate from geometry
  holding(c): attached(c)
  at_hand(c, s): within(c, s, 0.12)
  reachable(s): inside(handover, s)

init:
  - reachable(cup_spot)

goal:                        # the person has the cup: at the hand, and the gripper no longer holds it
  - at_hand(cup, cup_spot)
  - not holding(cup)
