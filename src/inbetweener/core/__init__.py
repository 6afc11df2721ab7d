"""Core geometry (numpy only): drawings, tangents, curves, smoothing, transforms."""
