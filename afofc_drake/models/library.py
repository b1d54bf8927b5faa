"""example-robot-data: where its robots are on this machine (version 6 ships data only, under
``cmeel.prefix/share/example-robot-data/robots`` in site-packages)."""

import importlib.metadata
from functools import lru_cache
from pathlib import Path

ERD_PACKAGE = "example-robot-data"


@lru_cache(maxsize=1)
def erd_share_dir() -> Path:
    """example-robot-data's share folder (holds `robots/`), found through its installed files."""
    try:
        dist = importlib.metadata.distribution(ERD_PACKAGE)
    except importlib.metadata.PackageNotFoundError as err:
        raise FileNotFoundError(f"the {ERD_PACKAGE} package is not installed") from err
    for f in dist.files or ():
        parts = Path(f).parts
        if "robots" in parts:
            robots = Path(dist.locate_file(Path(*parts[: parts.index("robots") + 1])))
            return robots.parent
    raise FileNotFoundError(f"no robots/ folder among the files of {ERD_PACKAGE}")
