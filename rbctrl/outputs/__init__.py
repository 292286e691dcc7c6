"""What a run produces for people: figures (:mod:`.plots`), the one-file meshcat animation
(:mod:`.animation`, :mod:`.recorder`, :mod:`.visuals`), the offline report (:mod:`.report`),
text tables (:mod:`.tables`) and notebook helpers (:mod:`.notebook`).
"""
