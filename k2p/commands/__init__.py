"""One module per ``k2p`` command (see ``k2p.cli.COMMANDS``)."""
