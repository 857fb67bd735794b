"""Spacetime constraints: problems over a whole time interval, their transcriptions, and solvers."""
