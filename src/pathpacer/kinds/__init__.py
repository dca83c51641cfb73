"""Limit kinds: one module per kind (see base.py for what a kind holds)."""
