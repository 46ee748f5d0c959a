"""Sweeps: many member runs of one base scenario (grid or Monte Carlo), and their aggregates."""
