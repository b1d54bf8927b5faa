"""A logged run replayed in Drake's Meshcat and exported as one self-contained HTML page.

Two copies of the arm, each a MultibodyPlant with its own SceneGraph and MeshcatVisualizer: the
real one at q(t) and a translucent ghost beside it at q_desired(t). The paper's arms show the
cylinders and tip spheres of their generated URDF; example-robot-data arms their own meshes (with
the collision geometry left out, which Drake would otherwise have to read too), or small spheres
in place of meshes where Drake cannot read the format. ``Meshcat.StaticHtml()`` embeds everything
(scripts and meshes), so the page works offline from a file.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import numpy as np
from pydrake.geometry import Meshcat, MeshcatParams, MeshcatVisualizer, MeshcatVisualizerParams, Rgba, Role
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.models.plant_config import LibraryRobot, two_link_arm_of
from afofc_drake.models.robots import ERD_PACKAGE, erd_share_dir, erd_urdf_path, weld_root
from afofc_drake.models.two_link import two_link_urdf
from afofc_drake.models.urdf_arm import UrdfArm, prepare_urdf, resolve_urdf_path
from afofc_drake.results.atomic import write_text_atomic

FRAME_RATE = 25.0  # [1/s] replay frames (the log is decimated to this)
GHOST_OPACITY = 0.35


@lru_cache(maxsize=1)
def _meshcat() -> Meshcat:
    """One Meshcat server per process, cleared between replays. It listens on localhost only (Drake's default is
    every interface): the replay is exported as a file, and no one else needs to reach the server."""
    return Meshcat(MeshcatParams(host="localhost"))


def visual_urdf(plant_config) -> str:
    """URDF text with visuals only, for any plant slot occupant (a UrdfArm's extra joints fixed, as in the loop)."""
    arm = two_link_arm_of(plant_config)
    if arm is not None:
        return two_link_urdf(arm)
    if isinstance(plant_config, UrdfArm):
        return prepare_urdf(plant_config.file, tuple(plant_config.joints)).visual_text
    assert isinstance(plant_config, LibraryRobot)
    return re.sub(r"<collision.*?</collision>", "", erd_urdf_path(plant_config.name).read_text(), flags=re.DOTALL)


def package_dirs(plant_config) -> dict:
    """package name -> folder for the visuals' package:// URIs."""
    if isinstance(plant_config, UrdfArm):
        return dict(prepare_urdf(plant_config.file, tuple(plant_config.joints)).package_dirs)
    return {ERD_PACKAGE: erd_share_dir()}


def _simple_geometry(urdf: str) -> str:
    return re.sub(r"<mesh[^>]*/>", '<sphere radius="0.04"/>', urdf)


def _add_arm(builder: DiagramBuilder, meshcat: Meshcat, urdf: str, prefix: str, packages: dict):
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    plant.set_name(f"{prefix}_plant")
    scene_graph.set_name(f"{prefix}_scene_graph")
    parser = Parser(plant)
    for name, folder in packages.items():
        parser.package_map().Add(name, str(folder))
    (model,) = parser.AddModelsFromString(urdf, "urdf")
    weld_root(plant, model)
    plant.Finalize()
    MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat,
                                   MeshcatVisualizerParams(prefix=prefix, role=Role.kIllustration))
    return plant


def _build(meshcat: Meshcat, urdf: str, packages: dict):
    builder = DiagramBuilder()
    robot = _add_arm(builder, meshcat, urdf, "robot", packages)
    ghost = _add_arm(builder, meshcat, urdf, "ghost", packages)
    return builder.Build(), robot, ghost


def _reach(plant, q) -> float:
    """[m] the farthest body origin or centre of mass from the world origin at q (ghost offset, camera)."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    far = 0.1
    for i in range(1, plant.num_bodies()):
        body = plant.get_body(BodyIndex(i))
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        points = [X_WB.translation()]
        if body.get_mass(context) > 0:
            points.append(X_WB @ body.CalcCenterOfMassInBodyFrame(context))
        far = max([far] + [float(np.linalg.norm(p)) for p in points])
    return far


def replay_html(plant_config, t, q, q_desired, saved_urdf: Path | None = None, target_path=None) -> str:
    """The replay page of logged q (len(t), n) and q_desired, as self-contained HTML text. A URDF arm whose file
    is absent here is drawn from ``saved_urdf`` (a result folder's arm.urdf; meshes it cannot find become
    spheres). ``target_path`` (K, 3) [m]: a task-space run's target, drawn as a line beside the arm."""
    meshcat = _meshcat()
    meshcat.Delete()
    meshcat.DeleteRecording()
    if isinstance(plant_config, UrdfArm) and saved_urdf is not None and saved_urdf.is_file() \
            and not resolve_urdf_path(plant_config.file).is_file():
        urdf, packages = saved_urdf.read_text(), {}
    else:
        urdf, packages = visual_urdf(plant_config), package_dirs(plant_config)
    try:
        diagram, robot, ghost = _build(meshcat, urdf, packages)
    except RuntimeError:  # a mesh format Drake does not read: simple geometry instead
        meshcat.Delete()
        diagram, robot, ghost = _build(meshcat, _simple_geometry(urdf), {})
    context = diagram.CreateDefaultContext()
    reach = _reach(robot, q_desired[0])
    offset = 2.2 * reach
    meshcat.SetTransform("/drake/ghost", RigidTransform([0.0, offset, 0.0]))
    meshcat.SetProperty("/drake/ghost", "modulated_opacity", GHOST_OPACITY)
    if target_path is not None and len(target_path) > 1:
        meshcat.SetLine("/drake/target_path", np.asarray(target_path, dtype=float).T, 2.0, Rgba(0.9, 0.1, 0.1, 1.0))
    robot_context = robot.GetMyMutableContextFromRoot(context)
    ghost_context = ghost.GetMyMutableContextFromRoot(context)
    meshcat.StartRecording(frames_per_second=FRAME_RATE, set_visualizations_while_recording=False)
    next_frame = -np.inf
    for k in range(len(t)):
        if t[k] < next_frame and k != len(t) - 1:
            continue
        next_frame = t[k] + 1.0 / FRAME_RATE
        context.SetTime(float(t[k]))
        robot.SetPositions(robot_context, q[k])
        ghost.SetPositions(ghost_context, q_desired[k])
        diagram.ForcedPublish(context)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    # After the recording, so the animation's first frame does not reset the view: both arms fill it.
    meshcat.SetCameraPose(np.array([2.6 * reach, offset / 2, 1.6 * reach]), np.array([0.0, offset / 2, 0.0]))
    return meshcat.StaticHtml()


def write_replay(result, path, saved_urdf: Path | None = None) -> Path:
    """Write the replay page of a Outcome to ``path`` (atomically); ``saved_urdf``: see ``replay_html``."""
    a = result.arrays
    path = Path(path)
    write_text_atomic(path, replay_html(result.scenario.plant, a["t"], a["q"], a["q_desired"], saved_urdf,
                                        a.get("frame_target")))
    return path


def empty_scene_html() -> str:
    """The same Meshcat page with nothing in the scene: what a replay looks like when nothing renders."""
    meshcat = _meshcat()
    meshcat.Delete()
    meshcat.DeleteRecording()
    return meshcat.StaticHtml()
