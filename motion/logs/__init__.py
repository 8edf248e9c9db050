"""SimSpark monitor logs: read them (any robot's root pose and joint angles, the ball), find the
kicks in them, and write them from our own rollouts. See docs/logs.md.

`import_log` reads a log in one streaming pass; `find_kicks` and `cut_kick` turn a robot's
track into kick trajectories; `write_log` writes a rollout as the server would log it.
"""

from .importer import ImportOptions, import_log
from .tracks import BallTrack, LogContent, RobotTrack
from .writer import LogWriteConfig, write_log

__all__ = ["BallTrack", "ImportOptions", "LogContent", "LogWriteConfig", "RobotTrack", "import_log", "write_log"]
