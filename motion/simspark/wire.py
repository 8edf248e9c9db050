"""The server's wire format: a 4-byte big-endian length, then an S-expression (ASCII).

``parse_sexp`` turns one message into nested lists of atoms (strings); ``MessageSocket`` sends
and receives framed messages on a TCP connection with a timeout, acknowledging reads at once
(TCP_QUICKACK) so that the server's next message is not held back by delayed ACKs.
"""

from __future__ import annotations

import re
import socket
import struct

from ..errors import ServerError

Sexp = str | list["Sexp"]
"""An atom or a list of S-expressions."""

_TOKEN = re.compile(r"[()]|[^\s()]+")
_LENGTH = struct.Struct(">I")
MAX_MESSAGE_BYTES: int = 64 << 20
"""A length prefix above this is garbage, not a message."""


def parse_sexp(text: str, what: str = "message") -> list[Sexp]:
    """All top-level expressions of ``text``: ``"(a (b 1))(c)"`` -> ``[["a", ["b", "1"]], ["c"]]``.
    Bare atoms between top-level lists are kept as strings. Unbalanced parentheses raise
    ``ServerError`` naming ``what``."""
    stack: list[list[Sexp]] = [[]]
    for token in _TOKEN.findall(text):
        if token == "(":
            child: list[Sexp] = []
            stack[-1].append(child)
            stack.append(child)
        elif token == ")":
            if len(stack) == 1:
                raise ServerError(f"malformed {what} from the server: unbalanced ')' in {_excerpt(text)}")
            stack.pop()
        else:
            stack[-1].append(token)
    if len(stack) != 1:
        raise ServerError(f"malformed {what} from the server: unclosed '(' in {_excerpt(text)}")
    return stack[0]


def format_sexp(expr: Sexp) -> str:
    """The text of one expression: ``["beam", "1", "2", "0"]`` -> ``"(beam 1 2 0)"``."""
    if isinstance(expr, str):
        return expr
    return "(" + " ".join(format_sexp(e) for e in expr) + ")"


def number(atom: Sexp, what: str) -> float:
    """A float atom; anything else is a ``ServerError`` naming ``what``."""
    try:
        return float(atom)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ServerError(f"malformed {what} from the server: expected a number, got {_excerpt(str(atom))}") from None


def frame(text: str) -> bytes:
    """One message on the wire."""
    payload = text.encode("ascii")
    return _LENGTH.pack(len(payload)) + payload


def _excerpt(text: str, limit: int = 80) -> str:
    text = " ".join(text.split())
    return repr(text if len(text) <= limit else text[:limit] + "...")


class MessageSocket:
    """A framed-message TCP connection to the server (agent or monitor port).

    ``what`` names the connection in errors ("agent connection to 127.0.0.1:3100").
    Every receive waits at most ``timeout_s``; a closed connection, a timeout or a bad length
    prefix is a ``ServerError``.
    """

    def __init__(
        self,
        host: str,
        port: int,
        *,
        timeout_s: float,
        what: str,
        server: str = "rcssserver3d",
        sync_hint: str = "k2p starts its servers with $agentSyncMode = true",
    ) -> None:
        """``server`` and ``sync_hint`` name the server and how it runs in sync mode in errors
        (rcssserver3d by default; the T1 agent's rcssservermj: ``--no-realtime``)."""
        self.what = f"{what} to {host}:{port}"
        self.timeout_s = timeout_s
        self._sync_hint = sync_hint
        try:
            self.sock = socket.create_connection((host, port), timeout=timeout_s)
        except OSError as exc:
            raise ServerError(
                f"cannot open the {self.what} ({exc.strerror or exc}); is {server} running there?"
            ) from None
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self._quickack = getattr(socket, "TCP_QUICKACK", None)
        self._buffer = bytearray()

    def send(self, text: str) -> None:
        try:
            self.sock.sendall(frame(text))
        except OSError as exc:
            raise ServerError(f"the server closed the {self.what} ({exc.strerror or exc})") from None

    def receive(self) -> str:
        """The next whole message (blocks at most ``timeout_s`` in total)."""
        header = self._read(_LENGTH.size)
        (length,) = _LENGTH.unpack(header)
        if length > MAX_MESSAGE_BYTES:
            raise ServerError(f"malformed message on the {self.what}: length prefix {length} bytes")
        payload = self._read(length)
        try:
            return payload.decode("ascii")
        except UnicodeDecodeError:
            raise ServerError(f"malformed message on the {self.what}: not ASCII text") from None

    def pending(self) -> bool:
        """Is a byte already waiting (without blocking)?"""
        if self._buffer:
            return True
        self.sock.setblocking(False)
        try:
            chunk = self.sock.recv(1 << 16)
        except (BlockingIOError, InterruptedError):
            return False
        except OSError:
            return True  # the next receive reports it
        finally:
            self.sock.settimeout(self.timeout_s)
        if not chunk:
            return True
        self._buffer += chunk
        return True

    def _read(self, n: int) -> bytes:
        while len(self._buffer) < n:
            try:
                chunk = self.sock.recv(max(1 << 16, n - len(self._buffer)))
            except TimeoutError:
                raise ServerError(
                    f"no message on the {self.what} for {self.timeout_s:g} s; the server hangs or runs without "
                    f"sync mode ({self._sync_hint})"
                ) from None
            except OSError as exc:
                raise ServerError(f"the server closed the {self.what} ({exc.strerror or exc})") from None
            if not chunk:
                raise ServerError(f"the server closed the {self.what}; did it crash? (see its output)")
            if self._quickack is not None:
                self.sock.setsockopt(socket.IPPROTO_TCP, self._quickack, 1)
            self._buffer += chunk
        out = bytes(self._buffer[:n])
        del self._buffer[:n]
        return out

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass
