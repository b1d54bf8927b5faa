"""A live Meshcat view of a running arm (``afofc arm --meshcat``): the replay's two arms, the real one at q and the
ghost at q_desired, updated as the arm moves, on the replay's localhost server."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from afofc_drake.pages.replay import GHOST_OPACITY, _build, _meshcat, _reach, package_dirs, visual_urdf

LIVE_RATE = 25.0  # [1/s] frames the arm process sends


class LiveView:
    """``show(q, q_desired)`` draws one frame. ``url`` is where to open it."""

    def __init__(self, plant_config, q0):
        self.meshcat = _meshcat()
        self.meshcat.Delete()
        self.diagram, self.robot, self.ghost = _build(self.meshcat, visual_urdf(plant_config),
                                                      package_dirs(plant_config))
        self.context = self.diagram.CreateDefaultContext()
        reach = _reach(self.robot, np.asarray(q0, dtype=float))
        offset = 2.2 * reach
        self.meshcat.SetTransform("/drake/ghost", RigidTransform([0.0, offset, 0.0]))
        self.meshcat.SetProperty("/drake/ghost", "modulated_opacity", GHOST_OPACITY)
        self.meshcat.SetCameraPose(np.array([2.6 * reach, offset / 2, 1.6 * reach]), np.array([0.0, offset / 2, 0.0]))
        self.robot_context = self.robot.GetMyMutableContextFromRoot(self.context)
        self.ghost_context = self.ghost.GetMyMutableContextFromRoot(self.context)
        self.url = self.meshcat.web_url()
        self.show(q0, q0)

    def show(self, q, q_desired) -> None:
        self.robot.SetPositions(self.robot_context, q)
        self.ghost.SetPositions(self.ghost_context, q_desired)
        self.diagram.ForcedPublish(self.context)
