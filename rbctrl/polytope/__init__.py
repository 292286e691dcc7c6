"""Polytopes of error models, Eqs. (21)–(22): vertices (:mod:`.vertex`), the paper's, box and
PCA builders (:mod:`.build`) and LP coverage of samples (:mod:`.coverage`).
"""
