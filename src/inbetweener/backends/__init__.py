"""Backends: everything a frame can be drawn into, through the pen protocol of :mod:`.pen`."""
