"""The request-MDP domain kind (seed 000): Dyna-Q over random Fourier features decides which voice
request moves the person into a pose where the strap motion succeeds. Heavy modules (sklearn,
pybullet) are imported where used."""
