"""Simulation: a plant under a scenario as a labelled trajectory (``run``), and the same run
written block by block in bounded memory (``stream``)."""
