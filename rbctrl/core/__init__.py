"""Shared helpers at the ground of the stack: atomic JSON/file writes (:mod:`.io`), array
checks at the public boundary (:mod:`.checks`) and the progress line (:mod:`.progress`).
"""
