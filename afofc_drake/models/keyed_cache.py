"""A cache held in the open: what a stage computes once per key in a process (an arm's plant, a file's knots, a
path's IK, a URDF's prepared text), named, counted and clearable, instead of a hidden ``functools.cache``."""


class KeyedCache:
    """What a stage computes once per key in a process (an arm's plant, a file's knots, a path's IK), held
    in the open: each cache is named, counts its hits and misses (``stats``: what a study's worker reports) and
    empties on ``clear()`` (a test's fresh start). Keys are text (a dataclass with lists does not hash)."""

    def __init__(self, name: str):
        self.name, self._items, self.hits, self.misses = name, {}, 0, 0

    def get(self, key, make):
        """The value under ``key``, made by ``make()`` the first time."""
        if key in self._items:
            self.hits += 1
        else:
            self.misses += 1
            self._items[key] = make()
        return self._items[key]

    def clear(self) -> None:
        self._items.clear()
        self.hits = self.misses = 0

    def __len__(self) -> int:
        return len(self._items)

    def stats(self) -> dict[str, int]:
        """{"NAME_hits", "NAME_misses", "NAME_size"}: flat, for a row."""
        return {f"{self.name}_hits": self.hits, f"{self.name}_misses": self.misses, f"{self.name}_size": len(self)}
