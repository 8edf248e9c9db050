"""The league's server, rcssserver3d 0.7.3 (SimSpark), as a kick simulator and a client.

* ``SimSparkWorld``: the ``KickSimulator`` the evaluation protocol drives (world.py);
* ``AgentConnection``: one robot on the agent port, in sync mode (agent.py);
* ``MonitorConnection``: the scene (ball, robot bodies) and the trainer commands (monitor.py);
* ``LocalServer``: a server process of our own on free ports, always stopped (server.py);
* the wire format, the perceptor parser and the effector messages (wire.py, perceptors.py,
  effectors.py). Build the server with ``../shared/simspark/build.sh``.
"""

from .agent import AgentConnection
from .monitor import MonitorConnection
from .perceptors import Percept, parse_percept
from .scene import SceneGraph, Snapshot
from .server import LocalServer, ServerInstall, find_server
from .world import ServerAddress, SimSparkWorld

__all__ = [
    "AgentConnection",
    "LocalServer",
    "MonitorConnection",
    "Percept",
    "SceneGraph",
    "ServerAddress",
    "ServerInstall",
    "SimSparkWorld",
    "Snapshot",
    "find_server",
    "parse_percept",
]
