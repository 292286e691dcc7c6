"""The paper's four experiments (:mod:`.scenarios`, :mod:`.setup`), their metrics
(:mod:`.metrics`) and Monte Carlo campaigns on any executor (:mod:`.montecarlo`,
:mod:`.campaign`).
"""
