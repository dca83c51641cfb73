"""Built-in robot models, shipped as URDF files inside the package.

The Racer3's acceleration and jerk limits and friction figures are illustrative defaults chosen by
pathpacer: Comau publishes none. They are sized so that velocity, acceleration and torque each bind
somewhere on typical paths; replace them with identified values for real work.
"""

from __future__ import annotations

from importlib import metadata, resources
from pathlib import Path

import numpy as np

from ..errors import InvalidInput
from ..robot import Robot

_EXAMPLE_ROBOT_DATA = "cmeel.prefix/share/example-robot-data/robots"  # where its wheels install the robots

#: Illustrative defaults for the Comau Racer3 (not identified values; Comau publishes none).
# sized (docs/paths.md) so that velocity, acceleration and torque each bind somewhere on each of the
# paper's paths A–D, as in the paper, and jerk too in the smooth experiment
RACER3_ACCELERATION_LIMIT = np.array([100.0, 100.0, 90.0, 120.0, 120.0, 180.0])        # [rad/s²]
RACER3_JERK_LIMIT = np.array([8000.0, 8000.0, 7200.0, 9600.0, 9600.0, 14400.0])        # [rad/s³]
RACER3_COULOMB_FRICTION = np.array([3.0, 3.5, 1.5, 0.7, 0.5, 0.3])                 # [N·m]
RACER3_VISCOUS_FRICTION = np.array([1.5, 1.5, 0.8, 0.3, 0.2, 0.1])                 # [N·m·s/rad]


def example_robot_data(relative: str = "") -> Path:
    """The path of a file (or the root folder, for "") of the ``example-robot-data`` package's robots, e.g.
    ``example_robot_data("panda_description/urdf/panda.urdf")``; ``pip install example-robot-data`` first."""
    try:
        root = Path(metadata.distribution("example-robot-data").locate_file(_EXAMPLE_ROBOT_DATA))
    except metadata.PackageNotFoundError:
        raise InvalidInput("example-robot-data is not installed: pip install example-robot-data (or "
                           "pip install -e '.[test]' in a pathpacer checkout).") from None
    path = root / relative
    if not path.exists():
        raise InvalidInput(f"example-robot-data has no {relative!r} under {root}.")
    return path


def urdf_path(name: str):
    """Path of a built-in URDF file (``racer3`` or ``planar2``)."""
    return resources.files(__name__).joinpath(f"{name}.urdf")


def racer3(friction: bool = True) -> Robot:
    """Comau Racer3 (Racer-3-0.63): 6 axes, URDF velocity and effort limits, illustrative acceleration,
    jerk and friction defaults (``RACER3_*``). ``friction=False`` leaves friction out."""
    with resources.as_file(urdf_path("racer3")) as file:
        return Robot.from_urdf(file, name="racer3",
                               coulomb_friction=RACER3_COULOMB_FRICTION if friction else 0.0,
                               viscous_friction=RACER3_VISCOUS_FRICTION if friction else 0.0,
                               acceleration_limit=RACER3_ACCELERATION_LIMIT, jerk_limit=RACER3_JERK_LIMIT)


def planar2() -> Robot:
    """A 2-DOF arm in the vertical x–z plane (links 0.5 m and 0.4 m, 2 kg and 1.5 kg), for tests and examples."""
    with resources.as_file(urdf_path("planar2")) as file:
        return Robot.from_urdf(file, name="planar2", acceleration_limit=[20.0, 30.0])


BUILT_IN = {"racer3": racer3, "planar2": planar2}
