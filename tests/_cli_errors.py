"""Running ``k2p`` in-process and checking that an error is one line on stderr."""

from __future__ import annotations


def cli_error(argv: list[str], capsys) -> str:
    """The one stderr line of a ``k2p`` run that fails with exit code 2."""
    from k2p.cli import main

    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]
