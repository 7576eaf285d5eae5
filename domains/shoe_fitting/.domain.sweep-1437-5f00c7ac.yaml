domain: shoe_fitting
kind: symbolic
description: a robot arm puts a shoe on a seated person's right foot
scene: scene.yaml
types:
- shoe
- foot
objects:
  shoe:
  - shoe
  foot:
  - right_foot
predicates:
  grasped:
  - shoe
  near:
  - foot
  reachable:
  - foot
  still:
  - foot
  fitted:
  - shoe
  - foot
preferences:
  speed:
    levels:
    - slow
    - medium
    - quick
    penalty: 0
    duration_factors:
      slow: 1.6
      medium: 1.0
      quick: 0.6
  verbosity:
    levels:
    - informative
    - quiet
    penalty: 2
    informs: informative
primitives:
  grasp_shoe:
    demos: demos/grasp_shoe
    model: tp-hsmm
    states: 6
  approach_foot:
    demos: demos_pose/approach_foot
    model: tp-hsmm
    states: 6
  insert_shoe:
    demos: demos_pose/insert_shoe
    model: tp-hsmm
    states: 6
  release_shoe:
    demos: demos/release_shoe
    model: tp-hsmm
    states: 6
  retreat:
    demos: demos/retreat
    model: tp-hsmm
    states: 6
actions:
  grasp_shoe:
    params:
      s: shoe
    primitive:
      name: grasp_shoe
      frames:
        target: s
    inform: I am going to pick up the shoe.
    pre:
    - not grasped(s)
    outcomes:
    - name: grasped
      p:
        slow: 0.98
        medium: 0.96
        quick: 0.92
      add:
      - grasped(s)
    - name: missed
      p: rest
      why: the gripper missed the shoe
    reward: -1
  approach_foot:
    params:
      s: shoe
      f: foot
    primitive:
      name: approach_foot
      frames:
        target: f
    inform: I am going to bring the shoe to your foot.
    pre:
    - grasped(s)
    - reachable(f)
    - not near(f)
    outcomes:
    - name: arrived
      p: rest
      add:
      - near(f)
    - name: pulled_back
      p:
        slower: 0.03
        match: 0.03
        quicker: 0.2
      del:
      - reachable(f)
      why: the person pulls the foot back, scared by a motion quicker than they like
      person: retract_foot
    reward: -1
  insert_shoe:
    params:
      s: shoe
      f: foot
    primitive:
      name: insert_shoe
      frames:
        target: f
    inform: I am going to put the shoe on your foot.
    pre:
    - grasped(s)
    - near(f)
    - reachable(f)
    - still(f)
    - not fitted(s, f)
    outcomes:
    - name: fitted
      p: rest
      add:
      - fitted(s, f)
    - name: foot_moved
      p:
        slower: 0.05
        match: 0.03
        quicker: 0.08
      del:
      - still(f)
      why: the foot moves during the insertion
      person: shift_foot
    - name: scared
      p:
        slower: 0.01
        match: 0.01
        quicker: 0.12
      del:
      - reachable(f)
      - near(f)
      why: the person pulls the foot away, scared by a quick insertion
      person: retract_foot
    - name: tired
      p:
        slower: 0.12
        match: 0.02
        quicker: 0.01
      del:
      - reachable(f)
      - near(f)
      why: the person tires of a slow insertion and lowers the foot
      person: lower_foot
    reward: -1
  release_shoe:
    params:
      s: shoe
      f: foot
    primitive:
      name: release_shoe
      frames:
        target: f
    inform: I am letting go of the shoe.
    pre:
    - grasped(s)
    - fitted(s, f)
    outcomes:
    - name: released
      p: rest
      del:
      - grasped(s)
    - name: pulled_off
      p: 0.03
      del:
      - grasped(s)
      - fitted(s, f)
      why: the person pulls the shoe off as the robot lets go
      person: pull_shoe_off
    reward: -1
  retreat:
    params:
      s: shoe
      f: foot
    primitive:
      name: retreat
      frames:
        target: f
    inform: I am moving the shoe away from your foot.
    pre:
    - grasped(s)
    - near(f)
    - not fitted(s, f)
    outcomes:
    - name: withdrawn
      p: 1
      del:
      - near(f)
    reward: -1
  ask_foot_back:
    params:
      f: foot
    speech: Could you put your foot back on the rest, please?
    pre:
    - not reachable(f)
    - not near(f)
    outcomes:
    - name: complied
      p: 0.85
      add:
      - reachable(f)
      - still(f)
      why: the person puts the foot back
      person: comply
    - name: ignored
      p: rest
      why: the person does not put the foot back
    reward: -1
  ask_keep_still:
    params:
      f: foot
    speech: Please keep your foot still for a moment.
    pre:
    - reachable(f)
    - not still(f)
    outcomes:
    - name: kept_still
      p: 0.85
      add:
      - still(f)
      why: the person holds the foot still
      person: keep_still
    - name: ignored
      p: rest
      why: the foot keeps moving
    reward: -1
sensing:
  grasped(s): attached(s)
  near(f): distance(gripper, f) < 0.20
  reachable(f): inside(fitting, f)
  still(f): within(f, f_rest, 0.02)
  fitted(s, f): within(s, f, 0.03)
init:
- reachable(right_foot)
- still(right_foot)
goal:
- fitted(shoe, right_foot)
- not grasped(shoe)
limits:
  max_steps: 60
  max_replans: 20
  dead_end_penalty: 1000
