"""Parametric uncertainty, Eq. (15) of the paper (:mod:`.spec`), and the batched
Latin-Hypercube Monte Carlo of η, λ, φ, Eqs. (12)–(13) (:mod:`.sampling`); the readings
that reproduce Tables 2–3 (:mod:`.reproduction`).
"""
