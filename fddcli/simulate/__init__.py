"""Simulation: a plant under a scenario as a labelled trajectory, or the same run written block
by block in bounded memory (``run``)."""
