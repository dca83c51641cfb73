"""Pure problem builders: each returns arrays and sparse matrices, none calls a solver."""
