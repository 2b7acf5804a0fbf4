"""Pictures of the bed (the paper's Fig. 2)."""

from .snapshot import COLORS, RASTER_THRESHOLD, draw_bed, save_snapshot

__all__ = ["COLORS", "RASTER_THRESHOLD", "draw_bed", "save_snapshot"]
