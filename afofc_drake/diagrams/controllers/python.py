"""``controller: !Python {factory, params}``: a controller of your own, loaded by import on every process.

``factory`` is ``"package.module:function"`` (importable where the run happens: an installed package, or a
module on the path) or ``"path/to/file.py:function"``. The function is called as ``function(**params)`` and
returns a builder ``add(*, builder, inputs) -> ControllerOutputs`` (the slot's contract, ``slot.py``), called
with keyword arguments. The check imports the factory and binds ``params`` to its signature (``validate``); the
factory itself is called once per build of the loop (``controller_builder``: by ``scenario.check_scenario``,
which hands the builder it made to the build of the scenario it checked; again only where a checked scenario
arrives without it, on a study's worker). So an import that fails, parameters it does not take, or a result
that is not callable are one-line errors before any run; a builder that returns something else than
``ControllerOutputs`` is one when the loop is built, still before any simulation.

A study's engine ships a ``file.py`` factory to every worker (Dask's ``upload_file``), so that a scheduler's
workers on other machines import it too; a ``package.module`` factory must be installed on them.
"""

import dataclasses
import functools
import importlib
import importlib.util
import inspect
import sys
import typing
from pathlib import Path

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from afofc_drake.diagrams.controllers.slot import ControllerInputs, ControllerOutputs
from afofc_drake.validation import CheckContext, InputError

# A parameter is a number or a list of numbers (pydrake's YAML reader tells them apart by their shape).
ParamValue = typing.Union[list[float], float]  # noqa: UP007 (pydrake's YAML reads typing.Union)


@dataclasses.dataclass
class Python:
    """A user's controller: ``factory(**params)`` returns its builder."""

    factory: str = ""  # "package.module:function" or "path/to/file.py:function"
    params: dict[str, ParamValue] = dataclasses.field(default_factory=dict)  # keyword arguments of the factory

    PER_JOINT = ()

    def validate(self, context: CheckContext) -> None:
        """The factory imports, and takes ``params`` (its signature binds them; it is not called here)."""
        factory = load_factory(self, context.prefix)
        try:
            signature = inspect.signature(factory)
        except (TypeError, ValueError):  # a callable without a signature: the call will tell
            return
        parameters = signature.parameters.values()
        if not any(p.kind == p.VAR_KEYWORD for p in parameters):  # the call's own word for a parameter it lacks
            taken = {p.name for p in parameters if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
            unknown = [name for name in self.params if name not in taken]
            if unknown:
                raise InputError(f"{context.field('params')}: {self.factory}: got an unexpected keyword argument "
                                 f"{unknown[0]!r}")
        try:
            signature.bind(**self.params)
        except TypeError as err:
            raise InputError(f"{context.field('params')}: {self.factory}: {err}") from err

    @property
    def file(self) -> Path | None:
        """The factory's file, for a ``file.py:function`` factory (None for a module)."""
        target = self.factory.rpartition(":")[0]
        return Path(target) if target.endswith(".py") else None


def _module(target: str, prefix: str):
    if not target.endswith(".py"):
        try:
            return importlib.import_module(target)
        except ImportError as err:
            raise InputError(f"{prefix}.factory: cannot import {target!r} ({err}); install it or put it on "
                             "PYTHONPATH, or give a file as path/to/file.py:function") from err
    path = Path(target)
    name = path.stem
    if not path.is_file():  # on a worker of another machine: the engine uploaded the file as a module
        if name in sys.modules or importlib.util.find_spec(name) is not None:
            return importlib.import_module(name)
        raise InputError(f"{prefix}.factory: no such file {target!r}")
    key = f"afofc_user_controller_{abs(hash(str(path.resolve())))}"
    if key not in sys.modules:
        spec = importlib.util.spec_from_file_location(key, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[key] = module
        try:
            spec.loader.exec_module(module)
        except Exception as err:
            del sys.modules[key]
            raise InputError(f"{prefix}.factory: {target} fails on import: {type(err).__name__}: {err}") from err
    return sys.modules[key]


def load_factory(config: Python, prefix: str = "controller"):
    """The factory function that ``config.factory`` names; InputError naming the field otherwise."""
    target, sep, name = config.factory.rpartition(":")
    if not sep or not target or not name:
        raise InputError(f"{prefix}.factory must look like package.module:function or path/to/file.py:function, "
                         f"got {config.factory!r}")
    function = getattr(_module(target, prefix), name, None)
    if not callable(function):
        raise InputError(f"{prefix}.factory: {target} has no function {name!r}")
    return function


def make_user_builder(config: Python, prefix: str = "controller"):
    """``factory(**params)`` (the one call of the factory for a build), checked to be callable; InputError naming
    the field otherwise."""
    factory = load_factory(config, prefix)
    try:
        built = factory(**config.params)
    except TypeError as err:
        raise InputError(f"{prefix}.params: {config.factory}: {err}") from err
    except InputError as err:
        raise InputError(f"{prefix}.params: {err}") from err
    if not callable(built):
        raise InputError(f"{prefix}.factory: {config.factory} returned {type(built).__name__}, not a builder "
                         "add(*, builder, inputs) -> ControllerOutputs")
    return built


def controller_builder(config: Python, prefix: str = "controller"):
    """The slot's builder of ``config``: ``add_python_controller`` bound to the user's builder it makes."""
    return functools.partial(add_python_controller, user_builder=make_user_builder(config, prefix))


def add_python_controller(*, config: Python, builder: DiagramBuilder, inputs: ControllerInputs,
                          user_builder=None) -> ControllerOutputs:
    """The blocks the user's builder adds (``user_builder``, made by ``controller_builder``; made here when not
    given); its result checked against the slot's contract."""
    if user_builder is None:
        user_builder = make_user_builder(config)
    outputs = user_builder(builder=builder, inputs=inputs)
    if not isinstance(outputs, ControllerOutputs):
        raise InputError(f"controller.factory: the builder of {config.factory} returned {type(outputs).__name__}, "
                         "not ControllerOutputs")
    if outputs.tau.size() != inputs.num_joints:
        raise InputError(f"controller.factory: the builder of {config.factory} gives a torque of "
                         f"{outputs.tau.size()} entries, not {inputs.num_joints} (one per joint)")
    bound = np.broadcast_to(np.asarray(outputs.torque_bound, dtype=float), (inputs.num_joints,))
    return dataclasses.replace(outputs, torque_bound=bound)
