name: subject1
arm_length: 0.66            # m, shoulder to palm
reach_range: 0.10              # m the held-out hand moves to meet the object
speed: 0.8                 # m/s, peak hand speed
reaction_delay: .nan        # s after the object is offered
condition: {posture: standing, sling: false, base: fixed, distance: 0.88}
