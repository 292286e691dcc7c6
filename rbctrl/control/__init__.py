"""Controllers: computed torque, Eq. (10) (:mod:`.controller`), the baselines of Section 6.1
(:mod:`.baselines`) and the paper's published constants (:mod:`.paper`).
"""
