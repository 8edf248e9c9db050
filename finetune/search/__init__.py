"""Parameter search over keyframe kicks (``k2p tune``) and kick look-up tables (``k2p kick-table``).

One concept per module: ``space`` (the searched parameters and how they change a motion),
``fitness`` (the score of a candidate from its protocol trials), ``evaluator`` (protocol trials
in worker processes), ``optimizers`` (scipy's dual annealing and differential evolution, pycma's
CMA-ES), ``journal`` (the JSON history, which is also what a resumed run replays), ``tune`` (the
search loop), and for tables ``grid``, ``variants``, ``table`` and ``query``. No torch here.
"""
