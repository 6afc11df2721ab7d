"""File formats: drawings and scenes as JSON (the layer above the core geometry)."""
