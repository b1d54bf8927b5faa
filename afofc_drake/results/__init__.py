"""A result folder on disk: the file names (``files``), atomic writes (``atomic``), saving and loading a run's
data (``folder``). Saving writes data only; ``afofc_drake.pages`` writes the pages of a saved folder."""

from afofc_drake.results.atomic import AtomicFolder, require_writable, write_text_atomic
from afofc_drake.results.folder import load_result, save_result

__all__ = ["AtomicFolder", "load_result", "require_writable", "save_result", "write_text_atomic"]
