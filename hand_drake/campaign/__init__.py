"""Grasp campaigns: many trials over sampled parameters, locally or on Dask."""
