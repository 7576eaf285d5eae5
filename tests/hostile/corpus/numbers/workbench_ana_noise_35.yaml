worker: ana
description: fast with handovers (hand her the tool and she is much quicker)
simulated:
  speed: 0.9
  noise: .inf
  help: {hand_tool: 0.5, place_tool: 0.75, hold_part: 0.9, light: 0.92, co_lift: 0.85, guide: 0.9}
  ordering: [place_base, drill(left), fasten(left), drill(right), fasten(right), wire, close_cover]
  ordering_noise: 0.1
