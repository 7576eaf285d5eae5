"""The tidying goal-selection kind: learn what a person considers tidy and plan toward it (seed 004).

Light at import time: numpy only; scipy and matplotlib are imported where used.
"""
