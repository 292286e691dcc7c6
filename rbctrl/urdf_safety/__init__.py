"""Untrusted-URDF checks on bytes before Pinocchio reads them: XML limits and structure
(:mod:`.checks`), numeric values (:mod:`.values`), the kinematic tree (:mod:`.tree`), paths
confined to package folders (:mod:`.paths`) and the validation report (:mod:`.report`).
"""
