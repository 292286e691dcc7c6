"""The identified robot: :class:`~rbctrl.model.robot.Robot` (M, h, friction, regressors),
chain reduction (:mod:`.chain`), link inertials (:mod:`.inertials`), perturbed copies
(:mod:`.perturb`), the robots known by name (:mod:`.catalogue`) and their summary (:mod:`.info`).
"""
