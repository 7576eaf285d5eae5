name: unsure
description: the robot does not know this person's speed; it plans against a prior and updates it by Bayes
speed: {prior: {low: 0.5, med: 0.3, high: 0.2}}
information: ip_randomly
