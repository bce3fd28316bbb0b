"""What a map import made, as `swarmphys import-map` reports it."""

from __future__ import annotations

from dataclasses import dataclass

from swarmphys.scenario.values import Point

__all__ = ["MapReport"]


@dataclass(frozen=True)
class MapReport:
    """What an import made, for the user (all lengths in m, areas in m^2)."""

    source: str
    area: float  # free area of the polygon written
    pixel_area: float  # free area of the kept region on the map, cell by cell
    obstacles: int
    vertices: int  # boundary + obstacle vertices written
    vertices_traced: int  # before simplification
    speck_cells: float  # despeckling: islands under this many cells were made free (0: off)
    despeckled: tuple[tuple[float, float, float], ...]  # (x, y, m^2) of each island made free
    tolerance: float  # the simplification tolerance that passed the passability check
    pinned: int  # traced vertices kept because they lie by a narrow passage
    bound_area: int
    bound_corridor: int  # the corridor bound (analysis/corridors.py), 0 when not computed
    narrowest: float | None  # narrowest passage a robot fits through, on the polygon written
    narrowest_at: Point | None
    narrowest_map: float | None  # the same on the map's own cells
    base: Point
    base_chosen: bool  # the base is the free point farthest from any wall
    warnings: tuple[str, ...] = ()

    def _specks(self) -> str:
        """What despeckling did: nothing by default, else the islands made free and where."""
        if self.speck_cells <= 0:
            return "every occupied or unknown island kept as an obstacle (no despeckling)"
        n = len(self.despeckled)
        where = ", ".join(f"({x:.2f}, {y:.2f}) {a:.4f} m^2" for x, y, a in self.despeckled[:5])
        more = f" and {n - 5} more" if n > 5 else ""
        total = sum(a for _, _, a in self.despeckled)
        at = f": {where}{more}" if n else ""
        return f"despeckled: {n} islands under {self.speck_cells:g} cells made free ({total:.3f} m^2){at}"

    def lines(self) -> list[str]:
        """The report as printed by `swarmphys import-map`."""
        where = f" at ({self.narrowest_at[0]:.2f}, {self.narrowest_at[1]:.2f})" if self.narrowest_at else ""
        cells = f"on the map's cells {self.narrowest_map:.2f} m" if self.narrowest_map is not None else ""
        if self.narrowest is not None:  # the floor's passage, with the map's when it is known
            narrow = f"{self.narrowest:.2f} m{where}" + (f" ({cells})" if cells else "")
        else:
            narrow = cells or "none (no passage narrows the floor)"
        how = "farthest from any wall" if self.base_chosen else "given"
        corridor = f", corridor bound {self.bound_corridor}" if self.bound_corridor else ""
        return [
            *self.warnings,
            f"free area {self.area:.1f} m^2 (map cells {self.pixel_area:.1f} m^2), "
            f"area bound {self.bound_area} robots{corridor}",
            f"{self.obstacles} obstacles, {self.vertices} vertices: of {self.vertices_traced} traced, "
            f"{self.pinned} held in place (by narrow passages, round obstacles and repairs) and the "
            f"rest simplified to {self.tolerance:.3g} m, then points on straight runs dropped; "
            "no wall cell's centre in the floor",
            self._specks(),
            f"narrowest passage kept: {narrow}",
            f"base station ({self.base[0]:.3f}, {self.base[1]:.3f}) ({how})",
        ]
