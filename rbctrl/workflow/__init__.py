"""The steps as functions: uncertainty (:mod:`.pipeline`) → design (:mod:`.design`, with
``design.json`` in :mod:`.design_file`) → simulate and animate (:mod:`.runner`), and the
demo (:mod:`.demo`). The CLI and the notebooks call these.
"""
