"""Bouncing-ball physics (docs/ball.md): fit a throw to 3D observations."""
from ._mbtrack import ball as _ball

fit = _ball.fit
read_observations = _ball.read_observations

__all__ = ["fit", "read_observations"]
