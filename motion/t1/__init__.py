"""RCSSServerMJ's Booster T1: its joint table (``table``, numpy-free), the model loaded from the
installed ``rcsssmj`` package (``model``; never copied into k2p), the alias table to the Nao's
joints (``aliases``), retargeting Nao kicks onto it (``retarget``), the PD keyframe player
(``player``), the official simulation in-process (``official``), k2p's own T1 kick world
(``world``) and a TCP agent for the server (``agent``). See docs/t1.md.

Importing this package imports nothing heavy; ``rcsssmj`` is needed only by ``model``,
``official`` and ``world`` (the extra ``pip install -e ".[rcssmj]"``).
"""
