"""Results -> pages: figures (``plots``), HTML pages (``report``), the Meshcat replay (``replay``), and the
pages of a run folder (``write_run_pages``). Pages read saved results; nothing below this stage knows them."""

from afofc_drake.pages.run_pages import save_run_with_pages, write_run_pages

__all__ = ["save_run_with_pages", "write_run_pages"]
