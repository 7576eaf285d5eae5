# The simulated workers' world (both worlds read it; the robot never does): control tick of the
# symbolic world, cue ambiguity, how well each taught instantiation really helps, and the worker's
# arm postures while working on each plate (degrees, for the sim world's standing person).
tick: 0.1                  # seconds per control tick of the symbolic world
ambiguity: 0.0             # probability the cues also show another applicable skill
quality:                   # how well each taught instantiation helps (1: best); the robot never reads this
  hand_tool_ana: 1.00
  hand_tool_ben: 1.08
  place_tool_ana: 1.00
  place_tool_ben: 1.03
  hold_part_ben: 1.15
  hold_part_ana: 1.00
  light_cai: 1.00
  light_ana: 1.05
  co_lift_ben: 1.00
  guide_cai: 1.00
postures:                    # the worker's right arm while doing a skill on a plate (or the skill named), and otherwise
  left: {right_shoulder_pitch: -11.2, right_shoulder_abduction: -31.0, right_elbow: 72.6}
  right: {right_shoulder_pitch: -22.9, right_shoulder_abduction: -3.5, right_elbow: 92.7}
  wire: {right_shoulder_pitch: -17.0, right_shoulder_abduction: -17.0, right_elbow: 82.6}   # at the middle of the base
  rest: {right_shoulder_pitch: -56.3, right_shoulder_abduction: 2.6, right_elbow: 119.2}
tools: {drill: drill, fasten: driver, wire: driver, close_cover: driver, place_base: driver}   # what hand_tool / place_tool bring for a skill
effects:                     # sim world: where a finished skill puts the parts (the worker's hands; task.sensing reads them back)
  place_base: [{move: base, to: [0.66, 0.0, 0.895], carry: [left, right]}]   # into the jig, the plates with it
  drill: [{move: "screw_{p}", to: "{p}", offset: [0.0, 0.0, 0.025]}]           # the screw set in the pilot hole
  fasten: [{move: "screw_{p}", to: "{p}", offset: [0.0, 0.0, 0.008]}]          # ... driven flush
  wire: [{move: cable, to: base, offset: [0.0, 0.0, 0.022]}]
  close_cover: [{move: cover, to: base, offset: [0.0, 0.0, 0.036]}]
set_down:                    # sim world: where the worker lays a tool down when the subtask is done (the robot returns it to the rack)
  drill: [0.50, -0.28, 0.91]
  driver: [0.52, 0.44, 0.94]
