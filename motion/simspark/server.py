"""A local rcssserver3d process of our own: found, configured, started and always stopped.

The server is looked up on PATH, then under ``$K2P_SIMSPARK_PREFIX``, then in the default
``~/.cache/k2p/simspark-0.7.3`` (what ``../shared/simspark/build.sh`` builds); its libraries go
on the child's LD_LIBRARY_PATH as the build's ``env.sh`` would put them. It runs with copies of
the installed ``rcssserver3d.rb`` and ``naosoccersim.rb`` written into a temporary folder (the
installed files are never touched), changed as k2p needs:

* sync mode (``$agentSyncMode = true``): the server waits for every agent's ``(syn)``, so a
  kick runs as fast as the machine allows and the same way every time; real time off;
* single-threaded server and agent control (with Ruby 3.1 the threaded modes segfault when a
  monitor connects);
* the monitor every cycle (``$monitorStep = 0.02``; the default 0.04 serves monitors and the
  trainer only every second cycle);
* no beam noise, no log file, no half time (``RuleHalfTime`` 1e9 s: a run of many trials must
  never reach the half-time break);
* free ports of our own for agents and monitors (``--agent-port``/``--server-port``; main.cpp
  sets ``$agentPort``/``$serverPort`` before the script runs ``sparkSetupServer``).

It stops with SIGINT (the server ignores SIGTERM), then SIGKILL after a timeout; on an
exception, at interpreter exit and on garbage collection alike.
"""

from __future__ import annotations

import atexit
import os
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import weakref
from dataclasses import dataclass
from pathlib import Path

from ..errors import ServerError

DEFAULT_PREFIX: Path = Path.home() / ".cache" / "k2p" / "simspark-0.7.3"
BUILD_HINT: str = "build it with ../shared/simspark/build.sh (about 10 min) or set K2P_SIMSPARK_PREFIX"
SERVER_NAME: str = "rcssserver3d"


@dataclass(frozen=True)
class ServerInstall:
    """Where the server and its files are."""

    executable: Path
    share_dir: Path
    """``PREFIX/share/rcssserver3d``: rcssserver3d.rb, naosoccersim.rb, the rsg files."""
    library_dirs: tuple[Path, ...]


def find_server() -> ServerInstall:
    """The installed server: PATH, then ``$K2P_SIMSPARK_PREFIX``, then the default prefix."""
    candidates: list[Path] = []
    on_path = shutil.which(SERVER_NAME)
    if on_path:
        candidates.append(Path(on_path).resolve().parent.parent)
    env_prefix = os.environ.get("K2P_SIMSPARK_PREFIX")
    if env_prefix:
        candidates.append(Path(env_prefix).expanduser())
    candidates.append(DEFAULT_PREFIX)
    for prefix in candidates:
        exe = prefix / "bin" / SERVER_NAME
        share = prefix / "share" / "rcssserver3d"
        if exe.is_file() and os.access(exe, os.X_OK) and (share / "rcssserver3d.rb").is_file():
            libs = tuple(p for p in (prefix / "lib" / "simspark", prefix / "lib" / "rcssserver3d") if p.is_dir())
            return ServerInstall(exe, share, libs)
    looked = ", ".join(str(p) for p in dict.fromkeys(candidates))
    raise ServerError(f"no {SERVER_NAME} found (looked on PATH and in {looked}); {BUILD_HINT}")


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("", 0))
        return int(s.getsockname()[1])


def _set_var(text: str, name: str, value: str, where: str) -> str:
    """Set ``$name = value`` in a Ruby script: replace its assignment, or add one at the top."""
    pattern = re.compile(rf"^\s*\${re.escape(name)}\s*=.*$", re.MULTILINE)
    line = f"${name} = {value}"
    if pattern.search(text):
        return pattern.sub(line, text)
    return f"{line}  # k2p\n{text}" if where == "top" else text


def _set_soccer_var(text: str, name: str, value: str) -> str:
    pattern = re.compile(rf"^(\s*)addSoccerVar\('{re.escape(name)}',.*$", re.MULTILINE)
    if not pattern.search(text):
        raise ServerError(f"the installed naosoccersim.rb sets no {name}; is it rcssserver3d 0.7.x?")
    return pattern.sub(rf"\1addSoccerVar('{name}', {value})  # k2p", text)


def write_scripts(install: ServerInstall, folder: Path, monitor_log_step_s: float | None = None) -> Path:
    """Our copies of rcssserver3d.rb and naosoccersim.rb in ``folder``; returns the first. With
    ``monitor_log_step_s`` the server's own MonitorLogger writes ``folder/sparkmonitor.log`` at that
    step (as a match's log: full scenes and 0.005 deltas)."""
    soccer = (install.share_dir / "naosoccersim.rb").read_text()
    for name, value in (("BeamNoiseXY", "0.0"), ("BeamNoiseAngle", "0.0"), ("RuleHalfTime", "1.0e9")):
        soccer = _set_soccer_var(soccer, name, value)
    (folder / "naosoccersim.rb").write_text(soccer)
    main = (install.share_dir / "rcssserver3d.rb").read_text()
    settings = {
        "agentSyncMode": "true",
        "enableRealTimeMode": "false",
        "serverMultiThreadedMode": "false",
        "threadedAgentControl": "false",
        "monitorStep": "0.02",
        "recordLogfile": "false" if monitor_log_step_s is None else "true",
        "enableInternalMonitor": "false",
    }
    if monitor_log_step_s is not None:
        settings["monitorLoggerStep"] = repr(float(monitor_log_step_s))
    for name, value in settings.items():
        main = _set_var(main, name, value, "top")
    run_line = re.compile(r"""^(\s*)run\s+["']naosoccersim\.rb["']""", re.MULTILINE)
    if not run_line.search(main):
        raise ServerError(
            f"{install.share_dir / 'rcssserver3d.rb'} does not run naosoccersim.rb; is it rcssserver3d 0.7.x?"
        )
    main = run_line.sub(lambda m: f'{m.group(1)}run "{folder / "naosoccersim.rb"}"', main)
    path = folder / "rcssserver3d.rb"
    path.write_text(main)
    return path


def _listening_inodes(port: int) -> set[str]:
    """Socket inodes listening on TCP ``port`` (Linux /proc)."""
    inodes: set[str] = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            cols = line.split()
            if len(cols) > 9 and cols[3] == "0A" and int(cols[1].rsplit(":", 1)[1], 16) == port:
                inodes.add(cols[9])
    return inodes


def _port_owner(pid: int, port: int) -> str:
    """Who listens on TCP ``port``: "none", "us" (process ``pid``), "other", or "unknown" (no
    /proc to ask)."""
    inodes = _listening_inodes(port)
    if not inodes:
        return "none"
    try:
        fds = os.listdir(f"/proc/{pid}/fd")
    except OSError:
        return "unknown"
    for fd in fds:
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:[") and target[8:-1] in inodes:
            return "us"
    return "other"


_LIVE: weakref.WeakSet[LocalServer] = weakref.WeakSet()


@atexit.register
def _stop_all() -> None:
    for server in list(_LIVE):
        server.stop()


class LocalServer:
    """One rcssserver3d child process on free ports of its own.

    Use as a context manager, or ``start()`` / ``stop()``; ``stop`` is also called at exit and
    when the object is collected, and the server is killed when the thread that started it
    ends (Linux PR_SET_PDEATHSIG), so no server outlives k2p: start it in the thread that uses
    it. While no robot is connected a sync-mode server runs freely and uses a core."""

    def __init__(
        self,
        install: ServerInstall | None = None,
        *,
        host: str = "127.0.0.1",
        startup_timeout_s: float = 30.0,
        stop_timeout_s: float = 5.0,
        monitor_log_step_s: float | None = None,
    ) -> None:
        """``monitor_log_step_s``: the server records its own monitor log (``monitor_log_path``,
        gone with the server's folder at ``stop``: copy it before)."""
        self.install = install or find_server()
        self.monitor_log_step_s = monitor_log_step_s
        self.host = host
        self.startup_timeout_s = startup_timeout_s
        self.stop_timeout_s = stop_timeout_s
        self.agent_port = 0
        self.monitor_port = 0
        self.process: subprocess.Popen | None = None
        self._folder: Path | None = None
        self._finalizer: weakref.finalize | None = None

    def __enter__(self) -> LocalServer:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    @property
    def log_path(self) -> Path | None:
        return None if self._folder is None else self._folder / "server.log"

    @property
    def monitor_log_path(self) -> Path | None:
        """The server's own monitor log (with ``monitor_log_step_s``), while it runs."""
        if self._folder is None or self.monitor_log_step_s is None:
            return None
        return self._folder / "sparkmonitor.log"

    def start(self) -> LocalServer:
        if self.process is not None:
            return self
        self._folder = Path(tempfile.mkdtemp(prefix="k2p-simspark-"))
        script = write_scripts(self.install, self._folder, self.monitor_log_step_s)
        try:
            for _attempt in range(3):
                self.agent_port, self.monitor_port = _free_port(), _free_port()
                if self.agent_port == self.monitor_port:
                    continue
                self._spawn(script)
                if self._wait_ready():
                    _LIVE.add(self)
                    return self
                self._kill()
            raise ServerError(
                f"rcssserver3d did not start listening on its ports within {self.startup_timeout_s:g} s "
                f"(three tries); its output: {self._tail()}"
            )
        except BaseException:
            self.stop()
            raise

    def _spawn(self, script: Path) -> None:
        env = dict(os.environ)
        libs = os.pathsep.join(str(p) for p in self.install.library_dirs)
        env["LD_LIBRARY_PATH"] = libs + (os.pathsep + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
        assert self._folder is not None
        log = open(self._folder / "server.log", "ab")
        try:
            self.process = subprocess.Popen(
                [
                    str(self.install.executable),
                    "--script-path",
                    str(script),
                    "--agent-port",
                    str(self.agent_port),
                    "--server-port",
                    str(self.monitor_port),
                ],
                cwd=self._folder,
                env=env,
                stdin=subprocess.DEVNULL,
                stdout=log,
                stderr=subprocess.STDOUT,
                start_new_session=True,  # a Ctrl-C in the terminal reaches us, and we stop the server
                preexec_fn=_die_with_parent,
            )
        finally:
            log.close()
        self._finalizer = weakref.finalize(self, _terminate, self.process, self.stop_timeout_s)

    def _wait_ready(self) -> bool:
        """True once our process listens on both ports; False if someone else holds one."""
        assert self.process is not None
        deadline = time.monotonic() + self.startup_timeout_s
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise ServerError(
                    f"rcssserver3d exited at start (code {self.process.returncode}); its output: {self._tail()}"
                )
            owners = [_port_owner(self.process.pid, p) for p in (self.agent_port, self.monitor_port)]
            if owners == ["us", "us"]:
                return True
            if "other" in owners:
                return False  # another process took a port between our check and the server's bind
            if "unknown" in owners and all(_accepts(self.host, p) for p in (self.agent_port, self.monitor_port)):
                return True  # no /proc to ask: trust the connection
            time.sleep(0.05)
        return False

    def _tail(self, lines: int = 3) -> str:
        path = self.log_path
        if path is None or not path.exists():
            return "(none)"
        text = [ln for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
        return " | ".join(text[-lines:]) or "(none)"

    def wait_exit(self, timeout_s: float) -> None:
        """Wait up to ``timeout_s`` for the process to end by itself."""
        if self.process is not None:
            try:
                self.process.wait(timeout_s)
            except subprocess.TimeoutExpired:
                pass

    def alive(self) -> bool:
        return self.process is not None and self.process.poll() is None

    def _kill(self) -> None:
        if self.process is not None:
            _terminate(self.process, self.stop_timeout_s)
            if self._finalizer is not None:
                self._finalizer.detach()
            self.process = None

    def stop(self) -> None:
        """SIGINT, then SIGKILL after ``stop_timeout_s``; removes the temporary folder."""
        self._kill()
        _LIVE.discard(self)
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None

    def describe_death(self) -> str:
        """Why the server is gone, for an error message."""
        if self.process is None:
            return "the server was stopped"
        code = self.process.poll()
        if code is None:
            return "the server still runs"
        return f"rcssserver3d exited (code {code}); its output: {self._tail()}"


def _die_with_parent() -> None:
    """In the child before exec: SIGKILL when the thread that started it dies (Linux), so even
    a k2p killed with SIGKILL leaves no server behind."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _accepts(host: str, port: int) -> bool:
    try:
        with socket.create_connection((host, port), timeout=0.2):
            return True
    except OSError:
        return False


def _terminate(process: subprocess.Popen, timeout_s: float) -> None:
    if process.poll() is not None:
        return
    try:
        process.send_signal(signal.SIGINT)
        process.wait(timeout_s)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait(timeout_s)
    except ProcessLookupError:
        pass
