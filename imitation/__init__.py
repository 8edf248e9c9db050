"""k2p.imitation: the cloning network, its training and the cloned policy (imports motion, torch)."""
