name: unsure_wants_slow
description: the robot does not know this person's speed (its prior favours medium); the person really wants slow
speed: {prior: {slow: 0.2, medium: 0.6, quick: 0.2}}
verbosity: informative
actual: {speed: slow}
